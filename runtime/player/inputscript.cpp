#include "inputscript.h"

#include "formats/readfile.h"
#include "mpml/suggest.h"

#include <QHash>

#include <cmath>

#include <algorithm>

namespace mpml3d::player {

QString InputValue::toString() const
{
    switch (type) {
    case Type::Number:
        return QString::number(number, 'g', 12);
    case Type::Bool:
        return boolean ? QStringLiteral("true") : QStringLiteral("false");
    case Type::String:
        return QStringLiteral("\"%1\"").arg(text);
    }
    return {};
}

InputScript InputScript::parse(const QString &text, const QString &fileName)
{
    InputScript s;
    s.fileName = fileName;
    const SourceMap map(text);
    qsizetype lineStart = 0;
    int lineNumber = 0;
    while (lineStart <= text.size()) {
        qsizetype lineEnd = text.indexOf(u'\n', lineStart);
        if (lineEnd < 0) lineEnd = text.size();
        ++lineNumber;
        QStringView line = QStringView(text).sliced(lineStart, lineEnd - lineStart);
        if (line.endsWith(u'\r')) line.chop(1);
        const auto parsed = script::parseInputLine(line);
        for (const script::Problem &p : parsed.problems) {
            Diagnostic d;
            d.range = map.range(lineStart + p.span.begin, lineStart + p.span.end);
            d.severity = Severity::Error;
            d.code = p.code == u"syntax" ? QStringLiteral("input-syntax") : p.code;
            d.message = p.message;
            if (p.replacement) {
                d.fix = Fix{p.fixTitle, {TextEdit{d.range, *p.replacement}}};
                for (const script::Span &more : p.alsoReplace)
                    d.fix->edits.append(TextEdit{
                        map.range(lineStart + more.begin, lineStart + more.end), *p.replacement});
            }
            s.diagnostics.append(d);
        }
        if (parsed.value) {
            const script::InputLine &l = *parsed.value;
            InputEvent e;
            e.time = l.time.number;
            e.entity = l.entity.toString();
            e.state = l.state.toString();
            switch (l.value.kind) {
            case script::Value::Kind::Number:
                e.value = {InputValue::Type::Number, l.value.number, false, {}};
                break;
            case script::Value::Kind::Bool:
                e.value = {InputValue::Type::Bool, 0, l.value.boolean, {}};
                break;
            default:
                e.value = {InputValue::Type::String, 0, false, l.value.text.toString()};
                break;
            }
            e.range = map.range(lineStart + l.span.begin, lineStart + l.span.end);
            e.entityRange = map.range(lineStart + l.entitySpan.begin, lineStart + l.entitySpan.end);
            e.stateRange = map.range(lineStart + l.stateSpan.begin, lineStart + l.stateSpan.end);
            e.valueRange = map.range(lineStart + l.value.span.begin, lineStart + l.value.span.end);
            e.line = lineNumber;
            s.events.push_back(std::move(e));
        }
        lineStart = lineEnd + 1;
    }
    std::stable_sort(s.events.begin(), s.events.end(),
                     [](const InputEvent &a, const InputEvent &b) { return a.time < b.time; });
    return s;
}

InputScript InputScript::parseFile(const QString &path)
{
    formats::FileRead r = formats::readFileBounded(path, kMaxBytes);
    if (!r.ok()) {
        InputScript s;
        s.fileName = path;
        Diagnostic d;
        d.code = r.status == formats::FileRead::Status::TooLarge ? QStringLiteral("too-large")
                                                                 : QStringLiteral("io");
        d.message = r.status == formats::FileRead::Status::TooLarge
                        ? formats::tooLargeMessage(kMaxBytes)
                        : QStringLiteral("cannot read the input file: %1").arg(r.error);
        d.range = {{1, 1, 0}, {1, 1, 0}};
        s.diagnostics.append(d);
        return s;
    }
    return parse(QString::fromUtf8(r.bytes), path);
}

Diagnostics InputScript::check(const Document &doc, const lang::Registry &registry) const
{
    struct Declared
    {
        const lang::EntityTypeSpec *type = nullptr;
        QHash<QString, lang::StateType> states;
    };
    QHash<QString, Declared> entities;
    for (int i : doc.elementsNamed(QStringLiteral("Entity"))) {
        const Element &e = doc.element(i);
        Declared d;
        d.type = registry.entityType(e.attributeValue(QStringLiteral("type")));
        if (!d.type) continue;
        for (const lang::StateSpec &st : d.type->states)
            d.states.insert(st.name, st.type);
        for (int c : e.children) {
            const Element &p = doc.element(c);
            if (!p.is(lang::ElementKind::StateParameter)) continue;
            const QString type = p.attributeValue(QStringLiteral("type"));
            d.states.insert(p.attributeValue(QStringLiteral("name")),
                            type == u"float"  ? lang::StateType::Float
                            : type == u"int"  ? lang::StateType::Int
                            : type == u"bool" ? lang::StateType::Bool
                                              : lang::StateType::String);
        }
        entities.insert(e.attributeValue(QStringLiteral("name")), d);
    }
    Diagnostics out;
    auto error = [&](const SourceRange &range, const QString &code, const QString &message) {
        Diagnostic d;
        d.range = range;
        d.code = code;
        d.message = message;
        out.append(d);
    };
    for (const InputEvent &e : events) {
        auto it = entities.constFind(e.entity);
        if (it == entities.constEnd()) {
            error(e.entityRange, QStringLiteral("unknown-entity"),
                  QStringLiteral("the script declares no entity '%1'%2")
                      .arg(e.entity, didYouMean(e.entity, entities.keys())));
            continue;
        }
        auto st = it->states.constFind(e.state);
        if (st == it->states.constEnd()) {
            QStringList names = it->states.keys();
            names.sort();
            error(e.stateRange, QStringLiteral("unknown-state"),
                  QStringLiteral("%1 has no state '%2'%3; its states are %4")
                      .arg(e.entity, e.state, didYouMean(e.state, names),
                           names.join(QStringLiteral(", "))));
            continue;
        }
        const bool number = *st == lang::StateType::Float || *st == lang::StateType::Int;
        const bool ok = number                         ? e.value.type == InputValue::Type::Number
                        : *st == lang::StateType::Bool ? e.value.type == InputValue::Type::Bool
                                                       : e.value.type == InputValue::Type::String;
        if (!ok)
            error(e.valueRange, QStringLiteral("type-mismatch"),
                  QStringLiteral("%1.%2 is a %3 state; %4 does not fit")
                      .arg(e.entity, e.state, lang::stateTypeName(*st), e.value.toString()));
        else if (*st == lang::StateType::Int && e.value.number != std::floor(e.value.number))
            error(e.valueRange, QStringLiteral("type-mismatch"),
                  QStringLiteral("%1.%2 is an int state; %3 is not a whole number")
                      .arg(e.entity, e.state, e.value.toString()));
    }
    return out;
}

bool InputScript::loadChecked(const QString &path, const Document &script, InputScript &out,
                              Diagnostics &diagnostics)
{
    out = parseFile(path);
    diagnostics = out.diagnostics;
    diagnostics += out.check(script);
    return !hasErrors(diagnostics);
}

} // namespace mpml3d::player
