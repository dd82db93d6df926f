#include "script.h"

#include <charconv>
#include <cstdint>
#include <deque>
#include <type_traits>

namespace mpml3d::script {

namespace {

/// Parses an ASCII decimal number (as the lexer accepts it) without QString's slow path.
double toNumber(QStringView digits)
{
    char buffer[64];
    const qsizetype n = std::min<qsizetype>(digits.size(), sizeof(buffer) - 1);
    for (qsizetype i = 0; i < n; ++i)
        buffer[i] = char(digits[i].unicode());
    double v = 0;
    std::from_chars(buffer, buffer + n, v);
    return v;
}

bool isNameStart(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128) return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u == '_';
    return c.isLetter();
}
bool isNameChar(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128)
        return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') ||
               u == '_';
    return c.isLetterOrNumber();
}
bool isSpaceChar(QChar c)
{
    const char16_t u = c.unicode();
    if (u < 128) return u == ' ' || (u >= '\t' && u <= '\r');
    return c.isSpace();
}

bool isOpenTypographicQuote(QChar c)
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

    Token next()
    {
        skipSpace();
        Token t;
        const qsizetype start = m_i;
        t.span = {start, start};
        if (m_i >= m_s.size()) {
            t.kind = Token::Kind::End;
            return t;
        }
        const QChar c = m_s[m_i];
        if (isNameStart(c)) {
            while (m_i < m_s.size() && isNameChar(m_s[m_i]))
                ++m_i;
            t.kind = Token::Kind::Name;
            t.text = m_s.sliced(start, m_i - start);
        } else if (c.isDigit() || (c == u'.' && m_i + 1 < m_s.size() && m_s[m_i + 1].isDigit())) {
            lexNumber(t);
        } else if (c == u'"' || c == u'\'') {
            lexString(t, c, false);
        } else if (isOpenTypographicQuote(c)) {
            typographic(m_i);
            lexString(t, c, true);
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
                return t;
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
                                   QStringLiteral("unexpected character '%1'").arg(t.text),
                                   std::nullopt,
                                   {}});
            }
        }
        t.span.end = m_i;
        return t;
    }

    qsizetype pos() const { return m_i; }
    void reset(qsizetype i) { m_i = i; }

private:
    void skipSpace()
    {
        while (m_i < m_s.size() && isSpaceChar(m_s[m_i]))
            ++m_i;
    }

    void typographic(qsizetype at)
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
    }

    void lexNumber(Token &t)
    {
        const qsizetype start = m_i;
        while (m_i < m_s.size() && m_s[m_i].isDigit())
            ++m_i;
        if (m_i < m_s.size() && m_s[m_i] == u'.') {
            ++m_i;
            while (m_i < m_s.size() && m_s[m_i].isDigit())
                ++m_i;
        }
        if (m_i < m_s.size() && (m_s[m_i] == u'e' || m_s[m_i] == u'E')) {
            qsizetype j = m_i + 1;
            if (j < m_s.size() && (m_s[j] == u'+' || m_s[j] == u'-')) ++j;
            if (j < m_s.size() && m_s[j].isDigit()) {
                m_i = j;
                while (m_i < m_s.size() && m_s[m_i].isDigit())
                    ++m_i;
            }
        }
        t.kind = Token::Kind::Number;
        t.text = m_s.sliced(start, m_i - start);
        t.number = toNumber(m_s.sliced(start, m_i - start));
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
        }
    }

    void lexString(Token &t, QChar open, bool typographicOpen)
    {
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
                if (c != u'"') typographic(m_i);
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
    std::deque<QString> m_escaped; ///< strings with escapes resolved (stable addresses)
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

    int add(Expr e)
    {
        m_nodes.push_back(std::move(e));
        return int(m_nodes.size()) - 1;
    }
    const Span &spanOf(int i) const { return m_nodes[size_t(i)].span; }

    int unaryNode(Expr::Op op, qsizetype begin, int operand)
    {
        Expr e;
        e.op = op;
        e.span = {begin, spanOf(operand).end};
        e.lhs = operand;
        return add(std::move(e));
    }

    int binary(Expr::Op op, int lhs, int rhs)
    {
        if (lhs < 0 || rhs < 0) return -1;
        Expr e;
        e.op = op;
        e.span = {spanOf(lhs).begin, spanOf(rhs).end};
        e.lhs = lhs;
        e.rhs = rhs;
        return add(std::move(e));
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
        Expr e;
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
            e.op = Expr::Op::State;
            e.entity = t.text;
            e.entitySpan = t.span;
            e.state = m_tok.text;
            e.stateSpan = m_tok.span;
            e.span = {t.span.begin, m_tok.span.end};
            advance();
            return add(std::move(e));
        }
        std::optional<Value> v = value();
        if (!v) return -1;
        e.op = Expr::Op::Literal;
        e.span = v->span;
        e.literal = std::move(*v);
        return add(std::move(e));
    }

    bool isNextPunct(const char *p)
    {
        const qsizetype save = m_lex.pos();
        const qsizetype problems = m_problems.size();
        const Token next = m_lex.next();
        m_lex.reset(save);
        m_problems.resize(problems); // the token is lexed again later
        return next.kind == Token::Kind::Punct && next.code == punctCode(p);
    }

    bool isWord(const char *w) const
    {
        return m_tok.kind == Token::Kind::Name && m_tok.text == QLatin1String(w);
    }

    void advance() { m_tok = m_lex.next(); }

    QStringView m_text;
    Lexer m_lex;
    Token m_tok;
};

bool isBlank(QStringView text)
{
    for (QChar c : text)
        if (!c.isSpace()) return false;
    return true;
}

} // namespace

bool isTypographicQuote(QChar c)
{
    switch (c.unicode()) {
    case 0x201C: // “
    case 0x201D: // ”
    case 0x201E: // „
    case 0x201F: // ‟
    case 0x2033: // ″
    case 0x2018: // ‘
    case 0x2019: // ’
    case 0x00AB: // «
    case 0x00BB: // »
        return true;
    default:
        return false;
    }
}

bool isName(QStringView text)
{
    if (text.isEmpty() || !isNameStart(text[0])) return false;
    for (QChar c : text)
        if (!isNameChar(c)) return false;
    return true;
}

QString Value::display() const
{
    switch (kind) {
    case Kind::String:
        return QStringLiteral("\"%1\"").arg(text);
    case Kind::Bool:
        return boolean ? QStringLiteral("true") : QStringLiteral("false");
    default:
        return text.toString();
    }
}

QString opSymbol(Expr::Op op)
{
    switch (op) {
    case Expr::Op::Not:
        return QStringLiteral("!");
    case Expr::Op::Neg:
        return QStringLiteral("-");
    case Expr::Op::And:
        return QStringLiteral("&&");
    case Expr::Op::Or:
        return QStringLiteral("||");
    case Expr::Op::Eq:
        return QStringLiteral("==");
    case Expr::Op::Ne:
        return QStringLiteral("!=");
    case Expr::Op::Lt:
        return QStringLiteral("<");
    case Expr::Op::Le:
        return QStringLiteral("<=");
    case Expr::Op::Gt:
        return QStringLiteral(">");
    case Expr::Op::Ge:
        return QStringLiteral(">=");
    case Expr::Op::Add:
        return QStringLiteral("+");
    case Expr::Op::Sub:
        return QStringLiteral("-");
    case Expr::Op::Mul:
        return QStringLiteral("*");
    case Expr::Op::Div:
        return QStringLiteral("/");
    case Expr::Op::Mod:
        return QStringLiteral("%");
    default:
        return {};
    }
}

bool EventRef::isNumericIndex() const
{
    if (index.isEmpty()) return false;
    for (QChar c : index)
        if (!c.isDigit()) return false;
    return true;
}

int EventRef::numericIndex() const
{
    return isNumericIndex() ? index.toInt() : 0;
}

Parsed<Command> parseCommand(QStringView text)
{
    Parsed<Command> out;
    if (isBlank(text)) {
        out.problems.append({{0, text.size()},
                             QStringLiteral("empty-action"),
                             QStringLiteral("the action holds no command; write one such as "
                                            "yuki.speak(\"Hello\")"),
                             std::nullopt,
                             {}});
        return out;
    }
    Parser p(text);
    Command c;
    const Token entity = p.peek();
    if (entity.kind != Token::Kind::Name) {
        if (entity.kind != Token::Kind::Error)
            p.error(entity.span,
                    QStringLiteral("expected a command such as yuki.speak(\"Hello\") but found %1")
                        .arg(p.describe(entity)));
        out.problems = p.m_problems;
        return out;
    }
    p.take();
    c.entity = entity.text;
    c.entitySpan = entity.span;
    c.span.begin = entity.span.begin;
    if (!p.expect(".", [&] {
            return QStringLiteral("'.' between the entity and the command (%1.command(...))")
                .arg(entity.text);
        })) {
        out.problems = p.m_problems;
        return out;
    }
    const Token name = p.peek();
    if (name.kind != Token::Kind::Name) {
        p.error(name.span, QStringLiteral("expected a command name after '%1.'").arg(entity.text));
        out.problems = p.m_problems;
        return out;
    }
    p.take();
    c.name = name.text;
    c.nameSpan = name.span;
    const qsizetype open = p.peek().span.begin;
    if (!p.expect("(", [&] { return QStringLiteral("'(' after %1.%2").arg(c.entity, c.name); })) {
        out.problems = p.m_problems;
        return out;
    }
    bool sawNamed = false;
    if (!p.isPunct(")")) {
        c.args.reserve(text.count(u',') + 1); // one allocation for the usual cases
        for (;;) {
            Argument a;
            const qsizetype argStart = p.peek().span.begin;
            if (p.peek().kind == Token::Kind::Name) {
                // name=value?
                const Token n = p.peek();
                const qsizetype save = p.m_lex.pos();
                p.take();
                if (p.isPunct("=")) {
                    p.take();
                    a.name = n.text;
                    a.nameSpan = n.span;
                    sawNamed = true;
                } else {
                    p.m_lex.reset(save);
                    p.m_tok = n;
                }
            }
            if (a.name.isEmpty() && sawNamed) {
                p.error(p.peek().span, QStringLiteral("a positional argument cannot follow named "
                                                      "arguments"));
                break;
            }
            std::optional<Value> v = p.value();
            if (!v) break;
            a.value = std::move(*v);
            a.span = {argStart, a.value.span.end};
            c.args.append(std::move(a));
            if (p.accept(",")) continue;
            break;
        }
    }
    if (!p.failed) {
        const qsizetype close = p.peek().span.end;
        if (p.expect(")", "',' or ')' in the argument list")) {
            c.argsSpan = {open, close};
            c.span.end = close;
            p.accept(";");
            p.expectEnd(QStringLiteral("the command (an action holds one command)"));
        }
    }
    out.problems = p.m_problems;
    if (!p.failed) out.value = c;
    return out;
}

Parsed<InputLine> parseInputLine(QStringView line)
{
    Parsed<InputLine> out;
    // Cut a trailing comment: a '#' outside quotes.
    QChar quote;
    qsizetype end = line.size();
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar c = line[i];
        if (!quote.isNull()) {
            if (c == u'\\')
                ++i;
            else if (c == quote)
                quote = QChar();
        } else if (c == u'"' || c == u'\'') {
            quote = c;
        } else if (c == u'#') {
            end = i;
            break;
        }
    }
    const QStringView text = line.first(end);
    if (isBlank(text)) return out;
    Parser p(text);
    InputLine l;
    std::optional<Value> time = p.value();
    if (!time || time->kind != Value::Kind::Number) {
        if (time)
            p.error(time->span, QStringLiteral("a line starts with the time in seconds, e.g. "
                                               "2.5 user.saysWord \"yes\""));
        out.problems = p.m_problems;
        return out;
    }
    if (time->number < 0) {
        p.error(time->span, QStringLiteral("times are 0 or more seconds"));
        out.problems = p.m_problems;
        return out;
    }
    l.time = *time;
    const Token entity = p.peek();
    if (entity.kind != Token::Kind::Name) {
        p.error(entity.span, QStringLiteral("expected entity.state after the time, e.g. "
                                            "user.attention"));
        out.problems = p.m_problems;
        return out;
    }
    p.take();
    if (!p.expect(".", "'.' between the entity and its state")) {
        out.problems = p.m_problems;
        return out;
    }
    const Token state = p.peek();
    if (state.kind != Token::Kind::Name) {
        p.error(state.span, QStringLiteral("expected a state name after '%1.'").arg(entity.text));
        out.problems = p.m_problems;
        return out;
    }
    p.take();
    l.entity = entity.text;
    l.entitySpan = entity.span;
    l.state = state.text;
    l.stateSpan = state.span;
    if (p.atEnd()) {
        p.error({text.size(), text.size()},
                QStringLiteral("expected the new value of %1.%2").arg(entity.text, state.text));
        out.problems = p.m_problems;
        return out;
    }
    std::optional<Value> value = p.value();
    if (!value) {
        out.problems = p.m_problems;
        return out;
    }
    if (value->kind == Value::Kind::Identifier)
        value->kind = Value::Kind::String; // a bare word is text
    l.value = std::move(*value);
    l.span = {l.time.span.begin, l.value.span.end};
    p.expectEnd(QStringLiteral("the value (one change per line)"));
    out.problems = p.m_problems;
    if (!p.failed) out.value = std::move(l);
    return out;
}

Parsed<Trigger> parseTrigger(QStringView text)
{
    Parsed<Trigger> out;
    if (isBlank(text)) return out;
    Parser p(text);
    Trigger t;
    const Token fn = p.peek();
    if (fn.kind != Token::Kind::Name || (fn.text != u"onEvent" && fn.text != u"onChange")) {
        if (fn.kind != Token::Kind::Error)
            p.error(fn.span,
                    QStringLiteral("expected onEvent(entity, \"state\", value) or "
                                   "onChange(entity, \"state\") but found %1")
                        .arg(p.describe(fn)),
                    QStringLiteral("unknown-trigger"));
        out.problems = p.m_problems;
        return out;
    }
    p.take();
    t.kind = fn.text == u"onEvent" ? Trigger::Kind::OnEvent : Trigger::Kind::OnChange;
    t.functionSpan = fn.span;
    t.span.begin = fn.span.begin;
    const int arity = t.kind == Trigger::Kind::OnEvent ? 3 : 2;
    const QString usage = t.kind == Trigger::Kind::OnEvent
                              ? QStringLiteral("onEvent(entity, \"state\", value)")
                              : QStringLiteral("onChange(entity, \"state\")");
    if (p.expect("(", [&] { return QStringLiteral("'(' after %1").arg(fn.text); })) {
        QList<Value> args;
        while (!p.failed) {
            std::optional<Value> v = p.value();
            if (!v) break;
            args.append(*v);
            if (!p.accept(",")) break;
        }
        if (!p.failed) {
            const qsizetype close = p.peek().span.end;
            if (p.expect(")", "',' or ')'")) {
                t.span.end = close;
                if (args.size() != arity) {
                    p.error({fn.span.begin, close},
                            QStringLiteral("%1 takes %2 arguments, not %3: %4")
                                .arg(fn.text)
                                .arg(arity)
                                .arg(args.size())
                                .arg(usage),
                            QStringLiteral("wrong-arguments"));
                } else {
                    t.entity = args[0];
                    t.state = args[1];
                    if (arity == 3) t.value = args[2];
                }
                p.accept(";");
                p.expectEnd(QStringLiteral("the trigger"));
            }
        }
    }
    out.problems = p.m_problems;
    if (!p.failed) out.value = t;
    return out;
}

Parsed<ExprTree> parseCondition(QStringView text)
{
    Parsed<ExprTree> out;
    if (isBlank(text)) {
        out.problems.append({{0, text.size()},
                             QStringLiteral("syntax"),
                             QStringLiteral("the condition is empty; write an expression such "
                                            "as user.attention < 0.3"),
                             std::nullopt,
                             {}});
        return out;
    }
    Parser p(text);
    p.m_nodes.reserve(16);
    const int root = p.orExpr();
    if (root >= 0) p.expectEnd(QStringLiteral("the condition"));
    out.problems = p.m_problems;
    if (root >= 0 && !p.failed) out.value = ExprTree{std::move(p.m_nodes), root};
    return out;
}

Parsed<QList<EventRef>> parseEventRefs(QStringView text)
{
    Parsed<QList<EventRef>> out;
    Parser p(text);
    QList<EventRef> refs;
    if (p.atEnd()) {
        p.error({0, text.size()}, QStringLiteral("no event given; write e.g. intro.end or a "
                                                 "perception name"));
    }
    while (!p.failed && !p.atEnd()) {
        EventRef r;
        const Token n = p.peek();
        if (n.kind != Token::Kind::Name) {
            if (n.kind != Token::Kind::Error)
                p.error(n.span, QStringLiteral("expected an activity or perception name but found "
                                               "%1")
                                    .arg(p.describe(n)));
            else
                p.failed = true;
            break;
        }
        p.take();
        r.name = n.text;
        r.nameSpan = n.span;
        r.span = n.span;
        if (p.accept("[")) {
            const Token idx = p.peek();
            if (idx.kind != Token::Kind::Number && idx.kind != Token::Kind::Name) {
                p.error(idx.span, QStringLiteral("expected a subaction number or phase name "
                                                 "inside [ ]"));
                break;
            }
            p.take();
            r.index = idx.text;
            r.indexSpan = idx.span;
            const qsizetype close = p.peek().span.end;
            if (!p.expect("]", "']'")) break;
            r.span.end = close;
        }
        if (p.accept(".")) {
            const Token pt = p.peek();
            if (pt.kind == Token::Kind::Name && (pt.text == u"begin" || pt.text == u"end")) {
                r.point = pt.text == u"begin" ? EventRef::Point::Begin : EventRef::Point::End;
                r.pointSpan = pt.span;
                r.span.end = pt.span.end;
                p.take();
            } else {
                const QString hint = (pt.text == u"start" || pt.text == u"started")
                                         ? QStringLiteral(" (did you mean 'begin'?)")
                                     : (pt.text == u"stop" || pt.text == u"finish" ||
                                        pt.text == u"finished" || pt.text == u"ended")
                                         ? QStringLiteral(" (did you mean 'end'?)")
                                         : QString();
                p.error(pt.span,
                        QStringLiteral("expected 'begin' or 'end' after '%1.'%2")
                            .arg(text.sliced(r.span.begin, r.span.end - r.span.begin), hint));
                break;
            }
        } else if (r.hasIndex()) {
            p.error({r.span.end, r.span.end},
                    QStringLiteral("a subaction reference needs .begin or .end, e.g. %1[%2].begin")
                        .arg(r.name, r.index));
            break;
        }
        refs.append(r);
        if (p.atEnd()) break;
        if (!p.expect(",", "',' between references")) break;
        if (p.atEnd()) p.error(p.peek().span, QStringLiteral("expected a reference after ','"));
    }
    out.problems = p.m_problems;
    if (!p.failed) out.value = refs;
    return out;
}

Parsed<QList<std::pair<QStringView, Span>>> parseNameList(QStringView text)
{
    Parsed<QList<std::pair<QStringView, Span>>> out;
    Parser p(text);
    QList<std::pair<QStringView, Span>> names;
    while (!p.failed && !p.atEnd()) {
        const Token n = p.peek();
        if (n.kind != Token::Kind::Name) {
            if (n.kind != Token::Kind::Error)
                p.error(n.span,
                        QStringLiteral("expected a task name but found %1").arg(p.describe(n)));
            else
                p.failed = true;
            break;
        }
        p.take();
        names.append({n.text, n.span});
        if (p.atEnd()) break;
        if (!p.expect(",", "',' between names")) break;
    }
    out.problems = p.m_problems;
    if (!p.failed) out.value = names;
    return out;
}

} // namespace mpml3d::script
