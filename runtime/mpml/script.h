#pragma once

#include <QList>
#include <QString>
#include <QStringView>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <optional>
#include <vector>

/// The small languages inside MPML3D's XML: commands (`yuki.speak("Hi")`), perception
/// triggers (`onEvent(yuki, "saysWord", "tomorrow")`), conditions
/// (`yuki.arousal > 0.5 and user.attention < 0.3`) and sync references (`q[4].begin`).
/// The parse functions are pure: spans are UTF-16 indices into the string they were
/// given; the Document maps them to source positions. Names and texts in the results are
/// views into that string (or into the value's own storage for a string with escapes):
/// keep the parsed string alive as long as the results. The lists in the results
/// allocate from the memory resource given (a Document passes its arena), by default
/// from the heap.
namespace mpml3d::script {

/// Half-open [begin, end) in UTF-16 code units. 32 bits each: the parser refuses files of
/// over 64 MiB, and a document holds several spans per element, attribute, argument and
/// condition node, so their size is much of a document's memory.
struct Span
{
    int32_t begin = -1;
    int32_t end = -1;

    constexpr Span() = default;
    constexpr Span(qsizetype b, qsizetype e) : begin(int32_t(b)), end(int32_t(e)) {}
    bool isValid() const { return begin >= 0; }
    friend constexpr bool operator==(Span, Span) = default;
};

struct Value
{
    enum class Kind { None, String, Number, Bool, Identifier };
    Kind kind = Kind::None;
    QStringView text;  ///< the string's content, the identifier, or the number as written
    QString owned;     ///< backs `text` when the string held escapes
    double number = 0; ///< Kind::Number
    bool boolean = false;
    Span span;

    QString display() const; ///< as an author would write it: "tomorrow" in quotes, 0.5, true
};

struct Argument
{
    QStringView name; ///< empty for a positional argument
    Span nameSpan;
    Value value;
    Span span;
};

struct Command
{
    explicit Command(std::pmr::memory_resource *memory = std::pmr::get_default_resource())
        : args(memory)
    {
    }

    QStringView entity;
    Span entitySpan;
    QStringView name;
    Span nameSpan;
    std::pmr::vector<Argument> args;
    Span argsSpan; ///< from '(' to ')' inclusive
    Span span;
};

struct Trigger
{
    enum class Kind { OnEvent, OnChange };
    Kind kind = Kind::OnEvent;
    Span functionSpan;
    Value entity;
    Value state;
    Value value; ///< OnEvent only
    Span span;
};

/// A node of a condition. Operands are indices into the tree's nodes.
struct Expr
{
    enum class Op {
        Literal,
        State,
        Not,
        Neg,
        And,
        Or,
        Eq,
        Ne,
        Lt,
        Le,
        Gt,
        Ge,
        Add,
        Sub,
        Mul,
        Div,
        Mod
    };
    Op op = Op::Literal;
    Value literal;      ///< Op::Literal
    QStringView entity; ///< Op::State
    Span entitySpan;
    QStringView state;
    Span stateSpan;
    int lhs = -1; ///< the operand of Not and Neg, the left one of binary operators
    int rhs = -1; ///< the right operand of binary operators
    Span span;
};

/// A parsed condition: its nodes in one block, and the root.
struct ExprTree
{
    std::pmr::vector<Expr> nodes;
    int root = -1;

    const Expr &node(int i) const { return nodes[size_t(i)]; }
    const Expr &rootNode() const { return nodes[size_t(root)]; }
};

QString opSymbol(Expr::Op op);

struct EventRef
{
    enum class Point { None, Begin, End };
    QStringView name;
    Span nameSpan;
    QStringView index; ///< "4" or "stroke"; empty without brackets
    Span indexSpan;
    Point point = Point::None;
    Span pointSpan;
    Span span;

    bool hasIndex() const { return indexSpan.isValid(); }
    bool isNumericIndex() const;
    int numericIndex() const; ///< 0 unless isNumericIndex()
};

/// A syntax problem, positioned in the parsed string.
struct Problem
{
    Span span;
    QString code;
    QString message;
    /// When set, replacing the text of `span` by this fixes the problem.
    std::optional<QString> replacement;
    QString fixTitle;
    /// More spans the fix replaces by the same text (a typographic quote's partner), so
    /// that one fix leaves no half-fixed pair behind.
    QList<Span> alsoReplace = {};
};

template<typename T> struct Parsed
{
    std::optional<T> value; ///< set when the text parsed (it may still carry lexical problems)
    QList<Problem> problems;
};

using EventRefs = std::pmr::vector<EventRef>;

/// One command: `entity.command(arg, ..., name=value, ...)`, optionally followed by ';'.
Parsed<Command> parseCommand(QStringView text,
                             std::pmr::memory_resource *memory = std::pmr::get_default_resource());

/// `onEvent(entity, "state", value)` or `onChange(entity, "state")`. Text that is only
/// white space yields no value and no problem (a perception with only a condition).
Parsed<Trigger> parseTrigger(QStringView text);

/// One line of a simulated user input file: `2.5 user.saysWord "tomorrow"`. A value may
/// be a string in quotes, a number, true or false, or a bare word (taken as a string).
/// Text after a '#' outside a string is a comment; a line that is only white space or a
/// comment yields no value and no problem.
struct InputLine
{
    Value time;
    QStringView entity;
    Span entitySpan;
    QStringView state;
    Span stateSpan;
    Value value;
    Span span;
};

Parsed<InputLine> parseInputLine(QStringView line);

/// A condition expression (see the language reference).
Parsed<ExprTree>
parseCondition(QStringView text,
               std::pmr::memory_resource *memory = std::pmr::get_default_resource());

/// Sync references / perception names separated by commas.
Parsed<EventRefs>
parseEventRefs(QStringView text,
               std::pmr::memory_resource *memory = std::pmr::get_default_resource());

/// Names separated by commas (startImmediately).
Parsed<QList<std::pair<QStringView, Span>>> parseNameList(QStringView text);

bool isName(QStringView text);

/// The typographic quotes that web pages and word processors put in place of ASCII ones.
bool isTypographicQuote(QChar c);

} // namespace mpml3d::script
