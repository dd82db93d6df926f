#include "script.h"

#include "scriptparser_p.h"

#include <QVarLengthArray>

#include <iterator>

namespace mpml3d::script {

using namespace detail;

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
    // 0-9 only, and few enough that toInt() cannot overflow.
    if (index.isEmpty() || index.size() > 9) return false;
    for (QChar c : index)
        if (c < u'0' || c > u'9') return false;
    return true;
}

int EventRef::numericIndex() const
{
    return isNumericIndex() ? index.toInt() : 0;
}

Parsed<Command> parseCommand(QStringView text, std::pmr::memory_resource *memory)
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
    Command c(memory);
    const Token entity = p.peek();
    if (entity.kind != Token::Kind::Name) {
        if (entity.kind != Token::Kind::Error)
            p.error(entity.span,
                    QStringLiteral("expected a command such as yuki.speak(\"Hello\") but found %1")
                        .arg(p.describe(entity)));
        out.problems = std::move(p.m_problems);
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
        out.problems = std::move(p.m_problems);
        return out;
    }
    const Token name = p.peek();
    if (name.kind != Token::Kind::Name) {
        p.error(name.span, QStringLiteral("expected a command name after '%1.'").arg(entity.text));
        out.problems = std::move(p.m_problems);
        return out;
    }
    p.take();
    c.name = name.text;
    c.nameSpan = name.span;
    const qsizetype open = p.peek().span.begin;
    if (!p.expect("(", [&] { return QStringLiteral("'(' after %1.%2").arg(c.entity, c.name); })) {
        out.problems = std::move(p.m_problems);
        return out;
    }
    bool sawNamed = false;
    // Gathered here, then put into the result's list at its size: one allocation.
    QVarLengthArray<Argument, 4> args;
    if (!p.isPunct(")")) {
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
            args.push_back(std::move(a));
            if (p.accept(",")) continue;
            break;
        }
    }
    c.args.reserve(size_t(args.size()));
    std::move(args.begin(), args.end(), std::back_inserter(c.args));
    if (!p.failed) {
        const qsizetype close = p.peek().span.end;
        if (p.expect(")", "',' or ')' in the argument list")) {
            c.argsSpan = {open, close};
            c.span.end = close;
            p.accept(";");
            p.expectEnd(QStringLiteral("the command (an action holds one command)"));
        }
    }
    out.problems = std::move(p.m_problems);
    if (!p.failed) out.value = std::move(c);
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
        out.problems = std::move(p.m_problems);
        return out;
    }
    if (time->number < 0) {
        p.error(time->span, QStringLiteral("times are 0 or more seconds"));
        out.problems = std::move(p.m_problems);
        return out;
    }
    l.time = *time;
    const Token entity = p.peek();
    if (entity.kind != Token::Kind::Name) {
        p.error(entity.span, QStringLiteral("expected entity.state after the time, e.g. "
                                            "user.attention"));
        out.problems = std::move(p.m_problems);
        return out;
    }
    p.take();
    if (!p.expect(".", "'.' between the entity and its state")) {
        out.problems = std::move(p.m_problems);
        return out;
    }
    const Token state = p.peek();
    if (state.kind != Token::Kind::Name) {
        p.error(state.span, QStringLiteral("expected a state name after '%1.'").arg(entity.text));
        out.problems = std::move(p.m_problems);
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
        out.problems = std::move(p.m_problems);
        return out;
    }
    std::optional<Value> value = p.value();
    if (!value) {
        out.problems = std::move(p.m_problems);
        return out;
    }
    if (value->kind == Value::Kind::Identifier)
        value->kind = Value::Kind::String; // a bare word is text
    l.value = std::move(*value);
    l.span = {l.time.span.begin, l.value.span.end};
    p.expectEnd(QStringLiteral("the value (one change per line)"));
    out.problems = std::move(p.m_problems);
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
        out.problems = std::move(p.m_problems);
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
        QVarLengthArray<Value, 3> args;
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
    out.problems = std::move(p.m_problems);
    if (!p.failed) out.value = std::move(t);
    return out;
}

Parsed<EventRefs> parseEventRefs(QStringView text, std::pmr::memory_resource *memory)
{
    Parsed<EventRefs> out;
    Parser p(text);
    EventRefs refs(memory);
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
        refs.push_back(r);
        if (p.atEnd()) break;
        if (!p.expect(",", "',' between references")) break;
        if (p.atEnd()) p.error(p.peek().span, QStringLiteral("expected a reference after ','"));
    }
    out.problems = std::move(p.m_problems);
    if (!p.failed) out.value = std::move(refs);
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
    out.problems = std::move(p.m_problems);
    if (!p.failed) out.value = std::move(names);
    return out;
}

Parsed<ExprTree> parseCondition(QStringView text, std::pmr::memory_resource *memory)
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
    // The nodes are built on the heap, then moved into `memory` in a block of their
    // exact size: a document holds thousands of conditions.
    Parser p(text);
    p.m_nodes.reserve(16);
    const int root = p.orExpr();
    if (root >= 0) p.expectEnd(QStringLiteral("the condition"));
    out.problems = std::move(p.m_problems);
    if (root >= 0 && !p.failed) {
        std::pmr::vector<Expr> nodes(memory);
        nodes.reserve(p.m_nodes.size());
        std::move(p.m_nodes.begin(), p.m_nodes.end(), std::back_inserter(nodes));
        out.value = ExprTree{std::move(nodes), root};
    }
    return out;
}

} // namespace mpml3d::script
