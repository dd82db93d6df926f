#pragma once

// Internal to the script languages: the lexer and the recursive-descent parser behind
// the parse functions of script.cpp.

#include "script.h"

#include <charconv>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace mpml3d::script::detail {

/// Parses an ASCII decimal number (as the lexer accepts it) without QString's slow path.
/// False when it is out of the range of a double (its magnitude above about 1.8e308, or
/// not zero and below about 4.9e-324), which from_chars would leave at 0.
inline bool toNumber(QStringView digits, double &v)
{
    char small[64];
    std::string large;
    char *buffer = small;
    if (digits.size() >= qsizetype(sizeof small)) {
        large.resize(size_t(digits.size()));
        buffer = large.data();
    }
    const qsizetype n = digits.size();
    for (qsizetype i = 0; i < n; ++i)
        buffer[i] = char(digits[i].unicode());
    v = 0;
    return std::from_chars(buffer, buffer + n, v).ec == std::errc();
}

/// 0-9 only: other scripts' digits (Arabic-Indic, fullwidth...) are not read as numbers.
inline bool isAsciiDigit(QChar c)
{
    return c.unicode() >= u'0' && c.unicode() <= u'9';
}
/// A digit of any script (QChar::isDigit), so that the lexer can name a foreign one.
inline bool isAnyDigit(QChar c)
{
    return c.unicode() < 128 ? isAsciiDigit(c) : c.isDigit();
}

inline bool isNameStart(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128) return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u == '_';
    return c.isLetter();
}
inline bool isNameChar(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128)
        return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') ||
               u == '_';
    return c.isLetterOrNumber();
}
inline bool isSpaceChar(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128) return u == ' ' || (u >= '\t' && u <= '\r');
    return c.isSpace();
}

inline bool isOpenTypographicQuote(QChar c)
{
    return isTypographicQuote(c);
}

struct Token
{
    enum class Kind { End, Name, Number, String, Punct, Error };
    Kind kind = Kind::End;
    Span span;
    QStringView text;     ///< name, number as written, string content, punctuation
    bool escaped = false; ///< String: `text` views the lexer's copy with escapes resolved
    double number = 0;
    uint32_t code = 0; ///< Punct: its one or two characters packed, see punctCode()
};

constexpr uint32_t punctCode(const char *p)
{
    return uint32_t(uint8_t(p[0])) | (p[0] && p[1] ? uint32_t(uint8_t(p[1])) << 8 : 0u);
}

class Lexer
{
public:
    Lexer(QStringView text, QList<Problem> &problems) : m_s(text), m_problems(problems) {}

    /// Lexes the next token into `t` (in place: a token returned by value would be
    /// copied once more on every step of the parser).
    void next(Token &t)
    {
        skipSpace();
        const qsizetype start = m_i;
        t.span = {start, start};
        t.text = {};
        t.escaped = false;
        if (m_i >= m_s.size()) {
            t.kind = Token::Kind::End;
            return;
        }
        const QChar c = m_s[m_i];
        if (isNameStart(c)) {
            while (m_i < m_s.size() && isNameChar(m_s[m_i]))
                ++m_i;
            t.kind = Token::Kind::Name;
            t.text = m_s.sliced(start, m_i - start);
        } else if (isAnyDigit(c) ||
                   (c == u'.' && m_i + 1 < m_s.size() && isAnyDigit(m_s[m_i + 1]))) {
            lexNumber(t);
        } else if (c == u'"' || c == u'\'') {
            lexString(t, c);
        } else if (isOpenTypographicQuote(c)) {
            lexString(t, c, typographic(m_i));
        } else {
            t.kind = Token::Kind::Punct;
            const char16_t u = c.unicode();
            const char16_t next = m_i + 1 < m_s.size() ? m_s[m_i + 1].unicode() : 0;
            // Two-character operators: == != <= >= && ||
            if ((next == u'=' && (u == u'=' || u == u'!' || u == u'<' || u == u'>')) ||
                (u == u'&' && next == u'&') || (u == u'|' && next == u'|')) {
                t.text = m_s.sliced(m_i, 2);
                t.code = uint32_t(u) | (uint32_t(next) << 8);
                m_i += 2;
                t.span.end = m_i;
                return;
            }
            bool single = false;
            switch (u) {
            case u'.':
            case u',':
            case u'(':
            case u')':
            case u'[':
            case u']':
            case u'=':
            case u'<':
            case u'>':
            case u'!':
            case u'+':
            case u'-':
            case u'*':
            case u'/':
            case u'%':
            case u';':
                single = true;
                break;
            default:
                break;
            }
            if (single) {
                t.text = m_s.sliced(m_i, 1);
                t.code = uint32_t(c.unicode());
                ++m_i;
            } else {
                ++m_i;
                if (c.isHighSurrogate() && m_i < m_s.size()) ++m_i;
                t.kind = Token::Kind::Error;
                t.text = m_s.sliced(start, m_i - start);
                m_problems.append({{start, m_i},
                                   QStringLiteral("syntax"),
                                   c.unicode() < 0x20 || c.unicode() == 0x7f
                                       ? QStringLiteral("unexpected control character U+%1")
                                             .arg(c.unicode(), 4, 16, QLatin1Char('0'))
                                       : QStringLiteral("unexpected character '%1'").arg(t.text),
                                   std::nullopt,
                                   {}});
            }
        }
        t.span.end = m_i;
    }

    qsizetype pos() const { return m_i; }
    void reset(qsizetype i) { m_i = i; }

private:
    void skipSpace()
    {
        while (m_i < m_s.size() && isSpaceChar(m_s[m_i]))
            ++m_i;
    }

    /// Reports a typographic quote used as a string delimiter; returns the problem's index.
    qsizetype typographic(qsizetype at)
    {
        const QChar q = m_s[at];
        m_problems.append({{at, at + 1},
                           QStringLiteral("typographic-quote"),
                           QStringLiteral("typographic quote %1 (U+%2) cannot delimit a string; "
                                          "use a plain \" quote")
                               .arg(q)
                               .arg(QString::number(q.unicode(), 16)
                                        .toUpper()
                                        .rightJustified(4, QLatin1Char('0'))),
                           QStringLiteral("\""),
                           QStringLiteral("Replace by a plain quote")});
        return m_problems.size() - 1;
    }

    /// The two quotes of one string: the fix of either replaces both.
    void pairQuotes(qsizetype open, qsizetype close)
    {
        Problem &a = m_problems[open], &b = m_problems[close];
        a.alsoReplace.append(b.span);
        b.alsoReplace.append(a.span);
        a.fixTitle = b.fixTitle = QStringLiteral("Replace both quotes by plain quotes");
    }

    /// Where a typographic quote inside an unterminated plain string looks like the
    /// string's end (followed by `)`, `,`, `;`, `]` or the end of the text): its index,
    /// or -1.
    qsizetype typographicEnd(qsizetype from) const
    {
        for (qsizetype i = from; i < m_s.size(); ++i) {
            if (!isTypographicQuote(m_s[i])) continue;
            qsizetype j = i + 1;
            while (j < m_s.size() && isSpaceChar(m_s[j]))
                ++j;
            if (j == m_s.size() || m_s[j] == u')' || m_s[j] == u',' || m_s[j] == u';' ||
                m_s[j] == u']')
                return i;
        }
        return -1;
    }

    void lexNumber(Token &t)
    {
        const qsizetype start = m_i;
        bool foreign = false; // a digit of another script
        auto digits = [&] {
            while (m_i < m_s.size() && isAnyDigit(m_s[m_i])) {
                foreign = foreign || !isAsciiDigit(m_s[m_i]);
                ++m_i;
            }
        };
        digits();
        if (m_i < m_s.size() && m_s[m_i] == u'.') {
            ++m_i;
            digits();
        }
        if (m_i < m_s.size() && (m_s[m_i] == u'e' || m_s[m_i] == u'E')) {
            qsizetype j = m_i + 1;
            if (j < m_s.size() && (m_s[j] == u'+' || m_s[j] == u'-')) ++j;
            if (j < m_s.size() && isAnyDigit(m_s[j])) {
                m_i = j;
                digits();
            }
        }
        t.kind = Token::Kind::Number;
        t.text = m_s.sliced(start, m_i - start);
        if (m_i < m_s.size() && isNameStart(m_s[m_i])) {
            qsizetype j = m_i;
            while (j < m_s.size() && isNameChar(m_s[j]))
                ++j;
            m_problems.append(
                {{start, j},
                 QStringLiteral("syntax"),
                 QStringLiteral("'%1' is not a number").arg(m_s.sliced(start, j - start)),
                 std::nullopt,
                 {}});
            m_i = j;
            t.kind = Token::Kind::Error;
        } else if (foreign) {
            QString ascii = t.text.toString();
            for (QChar &c : ascii)
                if (!isAsciiDigit(c) && c.isDigit()) c = QChar(u'0' + c.digitValue());
            m_problems.append({{start, m_i},
                               QStringLiteral("number-digits"),
                               QStringLiteral("'%1' is written with digits of another script; "
                                              "numbers use the digits 0-9: %2")
                                   .arg(t.text, ascii),
                               ascii,
                               QStringLiteral("Write %1").arg(ascii)});
            t.kind = Token::Kind::Error;
        } else if (!toNumber(t.text, t.number)) {
            m_problems.append({{start, m_i},
                               QStringLiteral("number-range"),
                               QStringLiteral("%1 is out of range: a number is at most about "
                                              "1.8e308 in size, and one that is not 0 at least "
                                              "about 4.9e-324")
                                   .arg(t.text),
                               std::nullopt,
                               {}});
            t.kind = Token::Kind::Error;
        }
    }

    /// `openProblem`: the typographic-quote problem of the opening quote, -1 for a plain one.
    void lexString(Token &t, QChar open, qsizetype openProblem = -1)
    {
        const bool typographicOpen = openProblem >= 0;
        const qsizetype start = m_i;
        ++m_i;
        // Fast path: a plain string without escapes is a slice of the text.
        if (!typographicOpen) {
            qsizetype j = m_i;
            while (j < m_s.size() && m_s[j] != open && m_s[j] != u'\\')
                ++j;
            if (j < m_s.size() && m_s[j] == open) {
                t.kind = Token::Kind::String;
                t.text = m_s.sliced(m_i, j - m_i);
                m_i = j + 1;
                return;
            }
        }
        QString content;
        for (;;) {
            if (m_i >= m_s.size()) {
                // "text” : a typographic quote where the string ends (pasted text, or one
                // quote of a pair fixed by hand): replacing it closes the string.
                if (const qsizetype q = typographicOpen ? -1 : typographicEnd(start + 1); q >= 0) {
                    m_problems.append({{q, q + 1},
                                       QStringLiteral("unterminated-string"),
                                       QStringLiteral("the string has no closing %1 quote; the "
                                                      "typographic quote %2 cannot close it")
                                           .arg(open, m_s[q]),
                                       QString(open),
                                       QStringLiteral("Replace %1 by a plain quote").arg(m_s[q])});
                    t.kind = Token::Kind::Error;
                    return;
                }
                m_problems.append({{start, m_s.size()},
                                   QStringLiteral("unterminated-string"),
                                   QStringLiteral("the string has no closing %1 quote")
                                       .arg(typographicOpen ? QChar(u'"') : open),
                                   std::nullopt,
                                   {}});
                t.kind = Token::Kind::Error;
                return;
            }
            const QChar c = m_s[m_i];
            if (!typographicOpen && c == open) {
                ++m_i;
                break;
            }
            if (typographicOpen && (isTypographicQuote(c) || c == u'"')) {
                if (c != u'"') pairQuotes(openProblem, typographic(m_i));
                ++m_i;
                break;
            }
            if (c == u'\\' && m_i + 1 < m_s.size()) {
                const QChar e = m_s[m_i + 1];
                m_i += 2;
                if (e == u'n')
                    content += u'\n';
                else if (e == u't')
                    content += u'\t';
                else
                    content += e;
                continue;
            }
            content += c;
            ++m_i;
        }
        t.kind = Token::Kind::String;
        m_escaped.push_back(std::move(content));
        t.escaped = true;
        t.text = m_escaped.back();
    }

    QStringView m_s;
    qsizetype m_i = 0;
    QList<Problem> &m_problems;
    /// Strings with escapes resolved. A vector, not a deque: it costs nothing until a
    /// string has escapes, and moving a QString keeps its characters where they are, so
    /// views stay valid when the vector grows.
    std::vector<QString> m_escaped;
};

class Parser
{
public:
    explicit Parser(QStringView text) : m_text(text), m_lex(text, m_problems) { advance(); }

    QList<Problem> m_problems;
    bool failed = false;

    const Token &peek() const { return m_tok; }
    Token take()
    {
        Token t = m_tok;
        advance();
        return t;
    }
    bool isPunct(const char *p) const
    {
        return m_tok.kind == Token::Kind::Punct && m_tok.code == punctCode(p);
    }
    bool accept(const char *p)
    {
        if (!isPunct(p)) return false;
        advance();
        return true;
    }

    void error(Span span, const QString &message, const QString &code = QStringLiteral("syntax"))
    {
        if (failed) return;
        failed = true;
        m_problems.append({span, code, message, std::nullopt, {}});
    }

    QString describe(const Token &t) const
    {
        switch (t.kind) {
        case Token::Kind::End:
            return QStringLiteral("the end of the text");
        case Token::Kind::String:
            return QStringLiteral("a string");
        case Token::Kind::Number:
            return QStringLiteral("'%1'").arg(t.text);
        default:
            return QStringLiteral("'%1'").arg(t.text);
        }
    }

    /// `what` describes the expected token; a callable is only called on failure.
    template<typename What> bool expect(const char *p, What &&what)
    {
        if (accept(p)) return true;
        QString w;
        if constexpr (std::is_invocable_v<What>)
            w = what();
        else
            w = QString::fromUtf8(what);
        if (m_tok.kind != Token::Kind::Error) // lexical errors are reported already
            error(m_tok.span, QStringLiteral("expected %1 but found %2").arg(w, describe(m_tok)));
        else
            failed = true;
        return false;
    }

    std::optional<Value> value()
    {
        Value v;
        const Token &t = m_tok;
        v.span = t.span;
        switch (t.kind) {
        case Token::Kind::String:
            v.kind = Value::Kind::String;
            if (t.escaped) {
                v.owned = t.text.toString();
                v.text = v.owned;
            } else {
                v.text = t.text;
            }
            break;
        case Token::Kind::Number:
            v.kind = Value::Kind::Number;
            v.text = t.text;
            v.number = t.number;
            break;
        case Token::Kind::Name:
            if (t.text == u"true" || t.text == u"false") {
                v.kind = Value::Kind::Bool;
                v.boolean = t.text == u"true";
            } else {
                v.kind = Value::Kind::Identifier;
            }
            v.text = t.text;
            break;
        case Token::Kind::Punct:
            if (t.text == u"-") {
                const Span minus = t.span;
                advance();
                if (m_tok.kind != Token::Kind::Number) {
                    error(m_tok.span, QStringLiteral("expected a number after '-'"));
                    return std::nullopt;
                }
                v.kind = Value::Kind::Number;
                v.number = -m_tok.number;
                v.span = {minus.begin, m_tok.span.end};
                v.text = m_text.sliced(minus.begin, m_tok.span.end - minus.begin);
                break;
            }
            [[fallthrough]];
        default:
            if (t.kind == Token::Kind::Error)
                failed = true;
            else
                error(t.span, QStringLiteral("expected a value (a string, a number, true, false "
                                             "or a name) but found %1")
                                  .arg(describe(t)));
            return std::nullopt;
        }
        advance();
        return v;
    }

    bool atEnd() const { return m_tok.kind == Token::Kind::End; }

    void expectEnd(const QString &after)
    {
        if (!atEnd() && !failed)
            error({m_tok.span.begin, m_text.size()},
                  QStringLiteral("unexpected %1 after %2").arg(describe(m_tok), after));
    }

    // Conditions: precedence climbing into m_nodes; a node is its index, -1 on failure.
    std::vector<Expr> m_nodes;

    /// A new node of `op` over `span`, made in place (a node is large: moving one costs).
    int add(Expr::Op op, Span span, int lhs = -1, int rhs = -1)
    {
        Expr &e = m_nodes.emplace_back();
        e.op = op;
        e.span = span;
        e.lhs = lhs;
        e.rhs = rhs;
        return int(m_nodes.size()) - 1;
    }
    Expr &node(int i) { return m_nodes[size_t(i)]; }
    const Span &spanOf(int i) const { return m_nodes[size_t(i)].span; }

    int unaryNode(Expr::Op op, qsizetype begin, int operand)
    {
        return add(op, {begin, spanOf(operand).end}, operand);
    }

    int binary(Expr::Op op, int lhs, int rhs)
    {
        if (lhs < 0 || rhs < 0) return -1;
        return add(op, {spanOf(lhs).begin, spanOf(rhs).end}, lhs, rhs);
    }

    int orExpr()
    {
        int lhs = andExpr();
        while (lhs >= 0 && (isPunct("||") || isWord("or"))) {
            advance();
            lhs = binary(Expr::Op::Or, lhs, andExpr());
        }
        return lhs;
    }
    int andExpr()
    {
        int lhs = notExpr();
        while (lhs >= 0 && (isPunct("&&") || isWord("and"))) {
            advance();
            lhs = binary(Expr::Op::And, lhs, notExpr());
        }
        return lhs;
    }
    int notExpr()
    {
        if (isPunct("!") || isWord("not")) {
            const qsizetype begin = m_tok.span.begin;
            advance();
            const int operand = notExpr();
            return operand < 0 ? -1 : unaryNode(Expr::Op::Not, begin, operand);
        }
        return comparison();
    }
    int comparison()
    {
        const int lhs = sum();
        static const std::pair<const char *, Expr::Op> ops[] = {
            {"==", Expr::Op::Eq}, {"!=", Expr::Op::Ne}, {"<=", Expr::Op::Le},
            {">=", Expr::Op::Ge}, {"<", Expr::Op::Lt},  {">", Expr::Op::Gt}};
        if (lhs < 0) return -1;
        if (m_tok.kind != Token::Kind::Punct) return lhs;
        for (const auto &[sym, op] : ops) {
            if (isPunct(sym)) {
                advance();
                return binary(op, lhs, sum());
            }
        }
        if (isPunct("=")) {
            error(m_tok.span, QStringLiteral("'=' is not a comparison; write '==' to compare"));
            return -1;
        }
        return lhs;
    }
    int sum()
    {
        int lhs = product();
        while (lhs >= 0 && (isPunct("+") || isPunct("-"))) {
            const Expr::Op op = isPunct("+") ? Expr::Op::Add : Expr::Op::Sub;
            advance();
            lhs = binary(op, lhs, product());
        }
        return lhs;
    }
    int product()
    {
        int lhs = unary();
        while (lhs >= 0 && (isPunct("*") || isPunct("/") || isPunct("%"))) {
            const Expr::Op op = isPunct("*")   ? Expr::Op::Mul
                                : isPunct("/") ? Expr::Op::Div
                                               : Expr::Op::Mod;
            advance();
            lhs = binary(op, lhs, unary());
        }
        return lhs;
    }
    int unary()
    {
        if (isPunct("-")) {
            const qsizetype begin = m_tok.span.begin;
            advance();
            const int operand = unary();
            return operand < 0 ? -1 : unaryNode(Expr::Op::Neg, begin, operand);
        }
        return primary();
    }
    int primary()
    {
        const Token t = m_tok;
        if (accept("(")) {
            const int inner = orExpr();
            if (inner < 0) return -1;
            if (!expect(")", "')'")) return -1;
            return inner;
        }
        if (t.kind == Token::Kind::Name &&
            (t.text == u"and" || t.text == u"or" || t.text == u"not") && !isNextPunct(".")) {
            error(t.span, QStringLiteral("expected a value but found '%1'").arg(t.text));
            return -1;
        }
        if (t.kind == Token::Kind::Name && t.text != u"true" && t.text != u"false") {
            advance();
            if (!isPunct(".")) {
                error(t.span, QStringLiteral("'%1' alone is not a value: write entity.state (e.g. "
                                             "user.attention), or put text in quotes")
                                  .arg(t.text));
                return -1;
            }
            advance();
            if (m_tok.kind != Token::Kind::Name) {
                error(m_tok.span, QStringLiteral("expected a state name after '%1.'").arg(t.text));
                return -1;
            }
            const int i = add(Expr::Op::State, {t.span.begin, m_tok.span.end});
            Expr &e = node(i);
            e.entity = t.text;
            e.entitySpan = t.span;
            e.state = m_tok.text;
            e.stateSpan = m_tok.span;
            advance();
            return i;
        }
        std::optional<Value> v = value();
        if (!v) return -1;
        const int i = add(Expr::Op::Literal, v->span);
        node(i).literal = std::move(*v);
        return i;
    }

    bool isNextPunct(const char *p)
    {
        const qsizetype save = m_lex.pos();
        const qsizetype problems = m_problems.size();
        Token next;
        m_lex.next(next);
        m_lex.reset(save);
        m_problems.resize(problems); // the token is lexed again later
        return next.kind == Token::Kind::Punct && next.code == punctCode(p);
    }

    bool isWord(const char *w) const
    {
        return m_tok.kind == Token::Kind::Name && m_tok.text == QLatin1String(w);
    }

    void advance() { m_lex.next(m_tok); }

    QStringView m_text;
    Lexer m_lex;
    Token m_tok;
};

inline bool isBlank(QStringView text)
{
    for (QChar c : text)
        if (!c.isSpace()) return false;
    return true;
}

} // namespace mpml3d::script::detail
