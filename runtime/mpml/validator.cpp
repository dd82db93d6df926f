#include "validator.h"

#include "parser.h"
#include "suggest.h"

#include <QHash>
#include <QSet>
#include <QVarLengthArray>

#include <charconv>
#include <unordered_map>
#include <cmath>
#include <functional>

namespace mpml3d {

using lang::ArgType;
using lang::StateType;
using lang::ValueType;
using script::EventRef;
using script::Expr;
using script::Value;

namespace {

/// A handful of named values (an entity's states, the entities): a linear search over a
/// few entries beats hashing.
template<typename V>
class SmallMap
{
public:
    V *find(QStringView key)
    {
        for (auto &[k, v] : m_items)
            if (k.size() == key.size() && k == key)
                return &v;
        return nullptr;
    }
    const V *find(QStringView key) const { return const_cast<SmallMap *>(this)->find(key); }
    bool contains(QStringView key) const { return find(key) != nullptr; }
    void insert(QStringView key, V value)
    {
        if (V *v = find(key))
            *v = std::move(value);
        else
            m_items.emplace_back(key, std::move(value));
    }
    QStringList keys() const
    {
        QStringList out;
        for (const auto &item : m_items)
            out << item.first.toString();
        return out;
    }
    const std::vector<std::pair<QStringView, V>> &items() const { return m_items; }

private:
    std::vector<std::pair<QStringView, V>> m_items;
};

/// FNV-1a over UTF-16 code units: names are short, and this is much cheaper than
/// QHash's seeded hash.
struct NameHash
{
    size_t operator()(QStringView s) const noexcept
    {
        uint64_t h = 1469598103934665603ull;
        for (QChar c : s) {
            h ^= c.unicode();
            h *= 1099511628211ull;
        }
        return size_t(h);
    }
};

struct StateInfo
{
    StateType type = StateType::String;
    int element = -1; ///< the StateParameter, or -1 for a built-in state
};

struct EntityInfo
{
    QStringView name;
    const lang::EntityTypeSpec *type = nullptr;
    int element = -1; ///< -1 for the implicit scene
    SmallMap<StateInfo> states;
};

bool parseNumber(QStringView s, double *out = nullptr)
{
    // The syntax of the schema's Number: optional sign, digits with an optional
    // fraction, an optional exponent; white space around it.
    const QStringView t = s.trimmed();
    QByteArray ascii;
    ascii.reserve(t.size());
    for (QChar c : t) {
        if (c.unicode() > 127)
            return false;
        ascii.append(char(c.unicode()));
    }
    const char *b = ascii.constData(), *e = b + ascii.size();
    if (b != e && *b == '+')
        ++b;
    double v = 0;
    const auto [end, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || end != e || b == e || !std::isfinite(v))
        return false;
    if (out)
        *out = v;
    return true;
}

bool parseInteger(QStringView s)
{
    const QStringView t = s.trimmed();
    qsizetype i = (!t.isEmpty() && (t[0] == u'+' || t[0] == u'-')) ? 1 : 0;
    if (i >= t.size())
        return false;
    for (; i < t.size(); ++i)
        if (t[i] < u'0' || t[i] > u'9')
            return false;
    return true;
}

bool parseBool(QStringView s)
{
    const QStringView t = s.trimmed();
    return t == u"true" || t == u"false" || t == u"1" || t == u"0";
}

bool parseVector3(QStringView s)
{
    const QStringList parts = s.toString().simplified().split(u' ', Qt::SkipEmptyParts);
    if (parts.size() != 3)
        return false;
    for (const QString &p : parts)
        if (!parseNumber(p))
            return false;
    return true;
}

enum class Type { Unknown, Number, String, Bool };

QString typeWord(Type t)
{
    switch (t) {
    case Type::Number: return QStringLiteral("a number");
    case Type::String: return QStringLiteral("text");
    case Type::Bool: return QStringLiteral("true/false");
    default: return QStringLiteral("a value");
    }
}

Type stateValueType(StateType t)
{
    switch (t) {
    case StateType::Float:
    case StateType::Int: return Type::Number;
    case StateType::Bool: return Type::Bool;
    case StateType::String: return Type::String;
    }
    return Type::Unknown;
}

Type literalType(const Value &v)
{
    switch (v.kind) {
    case Value::Kind::Number: return Type::Number;
    case Value::Kind::String: return Type::String;
    case Value::Kind::Bool: return Type::Bool;
    default: return Type::Unknown;
    }
}

class Checker
{
public:
    Checker(const Document &doc, const lang::Registry &registry, const ValidatorOptions &options)
        : m_doc(doc), m_registry(registry), m_options(options)
    {
    }

    Diagnostics run()
    {
        m_diags = m_doc.diagnostics;
        if (m_doc.elements.empty())
            return m_diags;
        m_inBody.assign(m_doc.elements.size(), 0);
        for (size_t i = 0; i < m_doc.elements.size(); ++i) {
            const int p = m_doc.elements[i].parent;
            m_inBody[i] = p >= 0 && (m_inBody[size_t(p)] || el(p).name == u"Body");
        }
        checkStructure(m_doc.root());
        collectEntities();
        collectActivities();
        checkReferences();
        checkCycles();
        sortDiagnostics(m_diags);
        return m_diags;
    }

private:
    // ---- reporting ------------------------------------------------------------------

    Diagnostic &add(Severity severity, Span span, const QString &code, const QString &message)
    {
        Diagnostic d;
        d.range = m_doc.range(span);
        d.severity = severity;
        d.code = code;
        d.message = message;
        m_diags.append(d);
        return m_diags.last();
    }
    Diagnostic &error(Span span, const QString &code, const QString &message)
    {
        return add(Severity::Error, span, code, message);
    }
    void related(Diagnostic &d, Span span, const QString &message)
    {
        d.related.append({m_doc.range(span), message});
    }
    void renameFix(Diagnostic &d, const QString &title, const QList<Span> &spans, const QString &to)
    {
        Fix fix{title, {}};
        for (const Span &s : spans)
            fix.edits.append({m_doc.range(s), to});
        d.fix = fix;
    }

    const Element &el(int i) const { return m_doc.element(i); }

    /// The span of an element's text without surrounding white space.
    Span trimmedText(const Element &e) const
    {
        qsizetype b = 0, n = e.text.size();
        while (b < n && e.text[b].isSpace())
            ++b;
        while (n > b && e.text[n - 1].isSpace())
            --n;
        return m_doc.textSpan(e, {b, n});
    }

    // ---- structure ------------------------------------------------------------------

    QStringList allowedParents(QStringView child) const
    {
        QStringList parents;
        for (const lang::ElementSpec &s : m_registry.elements())
            if (s.children.contains(child))
                parents << QStringLiteral("<%1>").arg(s.name);
        return parents;
    }

    void checkStructure(int index)
    {
        const Element &e = el(index);
        const Element *parent = e.parent >= 0 ? &el(e.parent) : nullptr;
        if (!e.spec) {
            const QStringList candidates =
                parent && parent->spec ? parent->spec->children : m_registry.elementNames();
            QString suggestion = closestMatch(e.name, candidates);
            if (suggestion.isEmpty())
                suggestion = closestMatch(e.name, m_registry.elementNames());
            Diagnostic &d = error(e.nameSpan, QStringLiteral("unknown-element"),
                                  QStringLiteral("unknown element <%1>%2")
                                      .arg(e.name,
                                           suggestion.isEmpty()
                                               ? QString()
                                               : QStringLiteral(" (did you mean <%1>?)").arg(suggestion)));
            if (!suggestion.isEmpty()) {
                QList<Span> spans{e.nameSpan};
                if (e.endTag.begin != e.startTag.begin)
                    spans.append({e.endTag.begin + 2, e.endTag.begin + 2 + e.name.size()});
                renameFix(d, QStringLiteral("Rename to <%1>").arg(suggestion), spans, suggestion);
            }
            return; // its content means nothing to this player
        }
        if (!parent) {
            if (e.name != u"MPML3D")
                error(e.nameSpan, QStringLiteral("misplaced-element"),
                      QStringLiteral("the document element must be <MPML3D>, not <%1>").arg(e.name));
        } else if (parent->spec && !parent->spec->children.contains(e.name)) {
            const QStringList parents = allowedParents(e.name);
            error(e.nameSpan, QStringLiteral("misplaced-element"),
                  QStringLiteral("<%1> is not allowed inside <%2>%3")
                      .arg(e.name, parent->name,
                           parents.isEmpty() ? QString()
                                             : QStringLiteral("; it belongs inside %1")
                                                   .arg(parents.join(QStringLiteral(" or ")))));
        }
        checkAttributes(e);
        if (e.spec->content == lang::Content::None && e.hasNonBlankText()) {
            const bool activityContainer = e.spec->children.contains(QStringLiteral("Action"));
            error(trimmedText(e), QStringLiteral("unexpected-text"),
                  activityContainer
                      ? QStringLiteral("text directly inside <%1> is not performed; put each "
                                       "command in an <Action> element")
                            .arg(e.name)
                      : QStringLiteral("<%1> holds no text, only elements").arg(e.name));
        }
        for (int child : e.children)
            checkStructure(child);
    }

    void checkAttributes(const Element &e)
    {
        auto attributeNames = [&] {
            QStringList names;
            for (const lang::AttributeSpec &s : e.spec->attributes)
                names << s.name;
            return names;
        };
        for (const Attribute &a : e.attributes) {
            // xml:lang, xsi:noNamespaceSchemaLocation and the like belong to XML itself.
            if (!a.spec && (a.name.startsWith(u"xml:") || a.name.startsWith(u"xsi:")))
                continue;
            if (!a.spec) {
                const QStringList names = attributeNames();
                const QString suggestion = closestMatch(a.name, names);
                Diagnostic &d = error(a.nameSpan, QStringLiteral("unknown-attribute"),
                                      QStringLiteral("<%1> has no attribute '%2'%3")
                                          .arg(e.name, a.name,
                                               suggestion.isEmpty()
                                                   ? (names.isEmpty()
                                                          ? QString()
                                                          : QStringLiteral("; it takes %1")
                                                                .arg(names.join(QStringLiteral(", "))))
                                                   : QStringLiteral(" (did you mean '%1'?)")
                                                         .arg(suggestion)));
                if (!suggestion.isEmpty())
                    renameFix(d, QStringLiteral("Rename to '%1'").arg(suggestion), {a.nameSpan},
                              suggestion);
                continue;
            }
            checkValue(e, a);
        }
        for (const lang::AttributeSpec &s : e.spec->attributes)
            if (s.required && !e.attribute(s.name))
                error(e.nameSpan, QStringLiteral("missing-attribute"),
                      QStringLiteral("<%1> needs the '%2' attribute: %3").arg(e.name, s.name, s.doc));
    }

    void invalidValue(const Attribute &a, const QString &message)
    {
        error(a.valueSpan, QStringLiteral("invalid-value"), message);
    }

    void checkValue(const Element &e, const Attribute &a)
    {
        const QStringView v = a.value;
        switch (a.spec->type) {
        case ValueType::Name:
        case ValueType::EntityRef:
        case ValueType::ManagerRef:
            if (!script::isName(v))
                invalidValue(a, QStringLiteral("'%1' is not a valid name: use letters, digits and "
                                               "'_', starting with a letter or '_'")
                                    .arg(v));
            break;
        case ValueType::Integer:
            if (!parseInteger(v))
                invalidValue(a, QStringLiteral("%1 must be a whole number, not '%2'").arg(a.name, v));
            break;
        case ValueType::Number:
            if (!parseNumber(v))
                invalidValue(a, QStringLiteral("%1 must be a number, not '%2'").arg(a.name, v));
            break;
        case ValueType::Weight: {
            double w = 0;
            if (!parseNumber(v, &w) || w < 0)
                invalidValue(a, QStringLiteral("%1 must be a number of 0 or more, not '%2'").arg(a.name, v));
            break;
        }
        case ValueType::Bool:
            if (!parseBool(v))
                invalidValue(a, QStringLiteral("%1 must be true or false, not '%2'").arg(a.name, v));
            break;
        case ValueType::Vector3:
            if (!parseVector3(v))
                invalidValue(a, QStringLiteral("%1 must be three numbers such as \"0 1.5 -2\", not "
                                               "'%2'")
                                    .arg(a.name, v));
            break;
        case ValueType::Enum:
            if (!a.spec->enumValues.contains(v)) {
                const QString suggestion = closestMatch(v, a.spec->enumValues);
                Diagnostic &d =
                    error(a.valueSpan, QStringLiteral("invalid-value"),
                          QStringLiteral("%1 must be one of %2, not '%3'%4")
                              .arg(a.name, a.spec->enumValues.join(QStringLiteral(", ")), v,
                                   suggestion.isEmpty()
                                       ? QString()
                                       : QStringLiteral(" (did you mean '%1'?)").arg(suggestion)));
                if (!suggestion.isEmpty())
                    renameFix(d, QStringLiteral("Change to '%1'").arg(suggestion), {a.valueSpan},
                              suggestion);
            }
            break;
        case ValueType::StateValue: {
            const QString type = e.attributeValue(QStringLiteral("type"));
            checkTypedValue(a.valueSpan, type, v, QStringLiteral("value"));
            break;
        }
        default:
            break;
        }
    }

    /// A StateParameter value against its declared type.
    void checkTypedValue(Span span, QStringView type, QStringView v, const QString &what)
    {
        QString problem;
        if (type == u"float" && !parseNumber(v))
            problem = QStringLiteral("a number");
        else if (type == u"int" && !parseInteger(v))
            problem = QStringLiteral("a whole number");
        else if (type == u"bool" && !parseBool(v))
            problem = QStringLiteral("true or false");
        if (!problem.isEmpty())
            error(span, QStringLiteral("invalid-value"),
                  QStringLiteral("the %1 of %2 %3 parameter must be %4, not '%5'")
                      .arg(what, type == u"int" ? QStringLiteral("an") : QStringLiteral("a"), type,
                           problem, v));
    }

    // ---- entities ---------------------------------------------------------------------

    void collectEntities()
    {
        EntityInfo scene;
        scene.name = u"scene";
        scene.type = m_registry.entityType(QStringLiteral("scene"));
        m_entities.insert(scene.name, scene);
        QHash<QStringView, int> firstByName;
        for (int i : m_doc.elementsNamed(QStringLiteral("Entity"))) {
            const Element &e = el(i);
            const Attribute *nameAttr = e.attribute(QStringLiteral("name"));
            const Attribute *typeAttr = e.attribute(QStringLiteral("type"));
            if (!nameAttr || !script::isName(nameAttr->value))
                continue;
            const QStringView name = nameAttr->value;
            if (name == u"scene" || name == u"camera") {
                error(nameAttr->valueSpan, QStringLiteral("reserved-name"),
                      QStringLiteral("'%1' is a reserved name (%2); choose another entity name")
                          .arg(name, name == u"scene" ? QStringLiteral("the scene itself")
                                                      : QStringLiteral("the viewer's camera")));
                continue;
            }
            if (firstByName.contains(name)) {
                const Element &first = el(firstByName[name]);
                Diagnostic &d = error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                                      QStringLiteral("there is already an entity named '%1'").arg(name));
                related(d, first.attribute(QStringLiteral("name"))->valueSpan,
                        QStringLiteral("'%1' first declared here").arg(name));
                continue;
            }
            firstByName.insert(name, i);
            EntityInfo info;
            info.name = name;
            info.element = i;
            info.type = typeAttr ? m_registry.entityType(typeAttr->value) : nullptr;
            if (info.type && !info.type->declarable)
                info.type = nullptr;
            if (info.type)
                for (const lang::StateSpec &s : info.type->states)
                    info.states.insert(s.name, {s.type, -1});
            checkEntityChildren(e, info);
            m_entities.insert(name, info);
        }
    }

    void checkEntityChildren(const Element &e, EntityInfo &info)
    {
        const QString typeName = info.type ? info.type->name : QString();
        if (info.type && info.type->usesResource && m_options.resources) {
            if (const Attribute *rp = e.attribute(QStringLiteral("resourcePath"))) {
                if (m_options.resources->findCharacter(rp->value.toString(), m_doc.fileName).isEmpty()) {
                    QStringList looked{QStringLiteral("beside the script")};
                    looked += m_options.resources->characterDirs();
                    add(Severity::Warning, rp->valueSpan, QStringLiteral("missing-resource"),
                        QStringLiteral("no character folder '%1' found (looked %2); the default "
                                       "character stands in")
                            .arg(rp->value, looked.join(QStringLiteral(", "))));
                }
            }
        }
        for (int c : e.children) {
            const Element &child = el(c);
            if (child.name == u"Property" && info.type) {
                const QString name = child.attributeValue(QStringLiteral("name"));
                const Attribute *nameAttr = child.attribute(QStringLiteral("name"));
                if (!nameAttr)
                    continue;
                const lang::PropertySpec *p = info.type->property(name);
                if (!p) {
                    QStringList known;
                    for (const lang::PropertySpec &ps : info.type->properties)
                        known << ps.name;
                    const QString suggestion = closestMatch(name, known);
                    add(Severity::Note, nameAttr->valueSpan, QStringLiteral("unknown-property"),
                        QStringLiteral("%1 entities have no property '%2'%3; this player ignores it")
                            .arg(typeName, name,
                                 suggestion.isEmpty()
                                     ? QString()
                                     : QStringLiteral(" (did you mean '%1'?)").arg(suggestion)));
                    continue;
                }
                const QStringView value = child.text.trimmed();
                bool ok = true;
                if (p->type == ValueType::Vector3)
                    ok = parseVector3(value);
                else if (p->type == ValueType::Number)
                    ok = parseNumber(value);
                if (!ok)
                    error(trimmedText(child), QStringLiteral("invalid-value"),
                          QStringLiteral("property '%1' must be %2, e.g. \"%3\", not '%4'")
                              .arg(name,
                                   p->type == ValueType::Vector3 ? QStringLiteral("three numbers")
                                                                 : QStringLiteral("a number"),
                                   p->example, value));
            } else if (child.name == u"StateParameter") {
                const Attribute *nameAttr = child.attribute(QStringLiteral("name"));
                const Attribute *typeAttr = child.attribute(QStringLiteral("type"));
                if (!nameAttr || !typeAttr || !script::isName(nameAttr->value))
                    continue;
                const QStringView name = nameAttr->value;
                if (const StateInfo *found = info.states.find(name)) {
                    const StateInfo &existing = *found;
                    Diagnostic &d = error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                                          existing.element < 0
                                              ? QStringLiteral("'%1' is a built-in state of %2 "
                                                               "entities; choose another name")
                                                    .arg(name, typeName)
                                              : QStringLiteral("%1 already has a state parameter "
                                                               "named '%2'")
                                                    .arg(info.name, name));
                    if (existing.element >= 0)
                        related(d, el(existing.element).attribute(QStringLiteral("name"))->valueSpan,
                                QStringLiteral("first declared here"));
                    continue;
                }
                StateType type = StateType::String;
                const QStringView t = typeAttr->value;
                if (t == u"float")
                    type = StateType::Float;
                else if (t == u"int")
                    type = StateType::Int;
                else if (t == u"bool")
                    type = StateType::Bool;
                info.states.insert(name, {type, c});
            }
        }
        // Adverb bindings read parameters declared anywhere in the entity.
        for (int c : e.children) {
            const Element &child = el(c);
            if (child.name != u"AdverbBinding")
                continue;
            const Attribute *p = child.attribute(QStringLiteral("parameter"));
            if (!p)
                continue;
            const StateInfo *it = info.states.find(p->value);
            if (!it || it->element < 0) {
                QStringList params;
                for (const auto &[key, state] : info.states.items())
                    if (state.element >= 0)
                        params << key.toString();
                error(p->valueSpan, QStringLiteral("unresolved-reference"),
                      QStringLiteral("%1 has no state parameter '%2'%3; declare it with "
                                     "<StateParameter name=\"%2\" type=\"float\" value=\"0\"/>")
                          .arg(info.name, p->value, didYouMean(p->value, params)));
            } else if (it->type != StateType::Float && it->type != StateType::Int) {
                error(p->valueSpan, QStringLiteral("type-mismatch"),
                      QStringLiteral("adverbs are numbers, but '%1' is a %2 parameter")
                          .arg(p->value, lang::stateTypeName(it->type)));
            }
        }
    }

    // ---- activities -------------------------------------------------------------------

    void collectActivities()
    {
        m_activities.reserve(m_doc.elements.size() / 2 + 1);
        m_startOn.assign(m_doc.elements.size(), nullptr);
        m_commandSpecs.assign(m_doc.elements.size(), nullptr);
        for (size_t i = 0; i < m_doc.elements.size(); ++i) {
            const Element &e = m_doc.elements[i];
            if (e.spec && e.spec->activity)
                m_startOn[i] = e.attribute(QStringLiteral("startOn"));
            if (!e.spec || !e.spec->activity || !isInBody(int(i)))
                continue;
            const Attribute *nameAttr = e.attribute(QStringLiteral("name"));
            if (!nameAttr || !script::isName(nameAttr->value))
                continue;
            const QStringView name = nameAttr->value;
            if (auto found = m_activities.find(name); found != m_activities.end()) {
                const Element &first = el(found->second);
                Diagnostic &d = error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                                      QStringLiteral("the name '%1' is already used by the <%2> "
                                                     "at line %3; activity names must be unique")
                                          .arg(name, first.name)
                                          .arg(m_doc.range(first.startTag).start.line));
                related(d, first.attribute(QStringLiteral("name"))->valueSpan,
                        QStringLiteral("'%1' first defined here").arg(name));
                continue;
            }
            m_activities.emplace(name, int(i));
        }
    }

    bool isInBody(int i) const { return m_inBody[size_t(i)]; }

    QStringList activityNames(const std::function<bool(const Element &)> &filter = {}) const
    {
        QStringList names;
        for (auto it = m_activities.cbegin(); it != m_activities.cend(); ++it)
            if (!filter || filter(el(it->second)))
                names << it->first.toString();
        names.sort();
        return names;
    }

    QStringList entityNames() const
    {
        QStringList names = m_entities.keys();
        names.sort();
        return names;
    }

    const EntityInfo *entity(QStringView name) const
    {
        return m_entities.find(name);
    }

    // ---- references, commands, perceptions ---------------------------------------------

    void checkReferences()
    {
        for (size_t i = 0; i < m_doc.elements.size(); ++i) {
            const Element &e = m_doc.elements[i];
            if (!e.spec)
                continue;
            for (const Attribute &a : e.attributes) {
                if (!a.spec)
                    continue;
                if (a.eventRefs)
                    for (const EventRef &r : *a.eventRefs)
                        checkEventRef(r);
                if (a.names)
                    checkTaskNames(*a.names);
                if (a.spec->type == ValueType::ManagerRef && script::isName(a.value) &&
                    !entity(a.value))
                    error(a.valueSpan, QStringLiteral("unresolved-reference"),
                          QStringLiteral("there is no entity '%1' to manage the task%2; use an "
                                         "entity name or 'scene'")
                              .arg(a.value, didYouMean(a.value, entityNames())));
                if (a.condition) {
                    const Type t = checkExpr(*a.condition, a.condition->root);
                    if (t != Type::Bool && t != Type::Unknown)
                        error(a.condition->rootNode().span, QStringLiteral("type-mismatch"),
                              QStringLiteral("the condition is %1, not true/false; compare it, "
                                             "e.g. ... > 0.5")
                                  .arg(typeWord(t)));
                }
                if ((a.spec->type == ValueType::Condition || a.spec->type == ValueType::Weight) &&
                    e.spec->content != lang::Content::Trigger) {
                    const Element *parent = e.parent >= 0 ? &el(e.parent) : nullptr;
                    if (!parent || parent->name != u"Selected")
                        add(Severity::Warning, a.nameSpan, QStringLiteral("ineffective-attribute"),
                            QStringLiteral("'%1' only has an effect on children of <Selected>")
                                .arg(a.name));
                }
            }
            if (e.command && isInBody(int(i)))
                m_commandSpecs[i] = checkCommand(e, *e.command);
            if (e.name == u"Perception") {
                if (e.trigger)
                    checkTrigger(*e.trigger);
                else if (!e.hasNonBlankText() && !e.attribute(QStringLiteral("condition")))
                    error(e.nameSpan, QStringLiteral("empty-perception"),
                          QStringLiteral("the perception has neither a trigger nor a condition; "
                                         "write e.g. onEvent(user, \"saysWord\", \"yes\")"));
            }
        }
    }

    void checkTaskNames(const QList<std::pair<QStringView, Span>> &names)
    {
        for (const auto &[name, span] : names) {
            auto it = m_activities.find(name);
            if (it == m_activities.end()) {
                error(span, QStringLiteral("unresolved-reference"),
                      QStringLiteral("there is no task '%1'%2")
                          .arg(name, didYouMean(name, activityNames([](const Element &x) {
                                                    return x.name == u"Task";
                                                }))));
            } else if (el(it->second).name != u"Task") {
                error(span, QStringLiteral("wrong-reference"),
                      QStringLiteral("'%1' is a <%2>; only tasks can be started here")
                          .arg(name, el(it->second).name));
            }
        }
    }

    void checkEventRef(const EventRef &r)
    {
        auto it = m_activities.find(r.name);
        if (it == m_activities.end()) {
            error(r.nameSpan, QStringLiteral("unresolved-reference"),
                  QStringLiteral("there is no activity or perception named '%1'%2")
                      .arg(r.name, didYouMean(r.name, activityNames())));
            return;
        }
        const Element &target = el(it->second);
        if (target.name == u"Perception") {
            if (r.hasIndex() || r.point != EventRef::Point::None)
                error(r.span, QStringLiteral("wrong-reference"),
                      QStringLiteral("'%1' is a perception: it fires, it has no begin, end or "
                                     "subactions; write just '%1'")
                          .arg(r.name));
            return;
        }
        if (r.point == EventRef::Point::None) {
            error(r.span, QStringLiteral("wrong-reference"),
                  QStringLiteral("'%1' is a <%2>; say which event: %1.begin or %1.end")
                      .arg(r.name, target.name));
            return;
        }
        if (!r.hasIndex())
            return;
        const QStringView command = target.command ? target.command->name : QStringView();
        if (command == u"speak") {
            if (!r.isNumericIndex()) {
                error(r.indexSpan, QStringLiteral("invalid-subaction"),
                      QStringLiteral("the subactions of a speech action are its words, numbered "
                                     "from 1; '%1' is not a number")
                          .arg(r.index));
                return;
            }
            const int index = r.numericIndex();
            const script::Command &c = *target.command;
            const QStringView text = c.args.isEmpty() ? QStringView() : c.args.first().value.text;
            const qsizetype words = lang::utteranceWordCount(text);
            if (index < 1 || index > words) {
                Diagnostic &d = error(r.indexSpan, QStringLiteral("invalid-subaction"),
                                      index < 1 ? QStringLiteral("words are numbered from 1")
                                                : QStringLiteral("'%1' says %2 word%3, so there is "
                                                                 "no word %4")
                                                      .arg(r.name)
                                                      .arg(words)
                                                      .arg(words == 1 ? "" : "s")
                                                      .arg(index));
                if (!c.args.isEmpty())
                    related(d, c.args.first().value.span, QStringLiteral("the utterance"));
            }
        } else if (command == u"gesture" || command == u"posture") {
            if (r.isNumericIndex() && r.numericIndex() < 1)
                error(r.indexSpan, QStringLiteral("invalid-subaction"),
                      QStringLiteral("gesture phases are numbered from 1"));
            // Phase names are checked against the gesture catalog once characters load.
        } else {
            error(r.span, QStringLiteral("invalid-subaction"),
                  QStringLiteral("only speech and gesture actions have subactions; '%1' is %2")
                      .arg(r.name, command.isEmpty() ? QStringLiteral("a <%1>").arg(target.name)
                                                     : QStringLiteral("a %1 action").arg(command)));
        }
    }

    void quoteFix(Diagnostic &d, const Value &v)
    {
        renameFix(d, QStringLiteral("Put quotes around %1").arg(v.text), {v.span},
                  QStringLiteral("\"%1\"").arg(v.text));
    }

    /// Returns the command's spec when entity and command are known.
    const lang::CommandSpec *checkCommand(const Element &e, const script::Command &c)
    {
        Q_UNUSED(e);
        const EntityInfo *target = entity(c.entity);
        if (!target) {
            error(c.entitySpan, QStringLiteral("unknown-entity"),
                  QStringLiteral("there is no entity '%1'%2; declare it in <Entities>")
                      .arg(c.entity, didYouMean(c.entity, entityNames())));
            return nullptr;
        }
        if (!target->type)
            return nullptr; // its type is wrong; reported on the entity
        const lang::CommandSpec *spec = target->type->command(c.name);
        if (!spec) {
            QStringList names;
            for (const lang::CommandSpec &cs : target->type->commands)
                names << cs.name;
            const QString suggestion = closestMatch(c.name, names);
            Diagnostic &d = error(c.nameSpan, QStringLiteral("unknown-command"),
                                  QStringLiteral("%1 entities have no command '%2'%3")
                                      .arg(target->type->name, c.name,
                                           suggestion.isEmpty()
                                               ? QStringLiteral("; they have %1").arg(names.join(QStringLiteral(", ")))
                                               : QStringLiteral(" (did you mean '%1'?)").arg(suggestion)));
            if (!suggestion.isEmpty())
                renameFix(d, QStringLiteral("Change to '%1'").arg(suggestion), {c.nameSpan}, suggestion);
            return nullptr;
        }
        QList<const script::Argument *> positional;
        QVarLengthArray<QStringView, 8> seen;
        for (const script::Argument &a : c.args) {
            if (a.name.isEmpty()) {
                positional.append(&a);
                continue;
            }
            if (std::find(seen.begin(), seen.end(), QStringView(a.name)) != seen.end()) {
                error(a.nameSpan, QStringLiteral("wrong-arguments"),
                      QStringLiteral("'%1' is given twice").arg(a.name));
                continue;
            }
            seen.append(a.name);
            if (const lang::ArgSpec *opt = spec->option(a.name)) {
                checkArgument(*target, *spec, *opt, a.value);
            } else if (spec->adverbArgs) {
                if (a.value.kind != Value::Kind::Number)
                    error(a.value.span, QStringLiteral("wrong-arguments"),
                          QStringLiteral("the adverb '%1' takes a number").arg(a.name));
            } else {
                QStringList names;
                for (const lang::ArgSpec &o : spec->options)
                    names << o.name;
                error(a.nameSpan, QStringLiteral("wrong-arguments"),
                      QStringLiteral("%1 has no named argument '%2'%3: %4")
                          .arg(c.name, a.name, didYouMean(a.name, names), spec->signature()));
            }
        }
        qsizetype required = 0;
        for (const lang::ArgSpec &s : spec->args)
            required += s.optional ? 0 : 1;
        if (positional.size() > spec->args.size()) {
            const script::Argument *extra = positional[spec->args.size()];
            error({extra->span.begin, positional.last()->span.end}, QStringLiteral("wrong-arguments"),
                  QStringLiteral("%1 takes %2 argument%3: %4")
                      .arg(c.name)
                      .arg(spec->args.size())
                      .arg(spec->args.size() == 1 ? "" : "s")
                      .arg(spec->signature()));
        } else if (positional.size() < required) {
            const lang::ArgSpec &missing = spec->args[positional.size()];
            error(c.argsSpan, QStringLiteral("wrong-arguments"),
                  QStringLiteral("%1 needs its '%2' argument: %3")
                      .arg(c.name, missing.name, spec->signature()));
        }
        for (qsizetype i = 0; i < std::min(positional.size(), spec->args.size()); ++i)
            checkArgument(*target, *spec, spec->args[i], positional[i]->value);

        if (c.name == u"setStateParameter" && positional.size() >= 2)
            checkSetState(*target, c, *positional[0], *positional[1],
                          positional.size() >= 3 ? positional[2] : nullptr);
        return spec;
    }

    void checkArgument(const EntityInfo &target, const lang::CommandSpec &cmd,
                       const lang::ArgSpec &spec, const Value &v)
    {
        const bool identifier = v.kind == Value::Kind::Identifier;
        auto wrong = [&](const QString &what) -> Diagnostic & {
            return error(v.span, QStringLiteral("wrong-arguments"),
                         QStringLiteral("the '%1' argument of %2 must be %3").arg(spec.name, cmd.name, what));
        };
        switch (spec.type) {
        case ArgType::String:
        case ArgType::GestureRef:
            if (v.kind != Value::Kind::String) {
                Diagnostic &d = wrong(QStringLiteral("a string in quotes"));
                if (identifier)
                    quoteFix(d, v);
            } else if (!spec.enumValues.isEmpty() && !spec.enumValues.contains(v.text)) {
                wrong(QStringLiteral("one of %1%2")
                          .arg(spec.enumValues.join(QStringLiteral(", ")),
                               didYouMean(v.text, spec.enumValues)));
            }
            break;
        case ArgType::Number:
            if (v.kind != Value::Kind::Number)
                wrong(QStringLiteral("a number"));
            else if (spec.name == u"seconds" && v.number < 0)
                wrong(QStringLiteral("0 or more seconds"));
            break;
        case ArgType::Bool:
            if (v.kind != Value::Kind::Bool)
                wrong(QStringLiteral("true or false"));
            break;
        case ArgType::Any:
            if (identifier) {
                Diagnostic &d = wrong(QStringLiteral("a string, a number, true or false"));
                quoteFix(d, v);
            }
            break;
        case ArgType::EntityRef:
            if (v.kind != Value::Kind::String && !identifier) {
                wrong(QStringLiteral("an entity name"));
            } else if (!entity(v.text) && v.text != u"camera") {
                error(v.span, QStringLiteral("unknown-entity"),
                      QStringLiteral("there is no entity '%1'%2; name an entity or 'camera'")
                          .arg(v.text, didYouMean(v.text, entityNames() << QStringLiteral("camera"))));
            }
            break;
        case ArgType::TaskRef:
            if (v.kind != Value::Kind::String && !identifier)
                wrong(QStringLiteral("a task name"));
            else
                checkTaskNames({{v.text, v.span}});
            break;
        case ArgType::StateRef:
            if (v.kind != Value::Kind::String) {
                Diagnostic &d = wrong(QStringLiteral("a state name in quotes"));
                if (identifier)
                    quoteFix(d, v);
            } else if (!target.states.contains(v.text)) {
                error(v.span, QStringLiteral("unknown-state"),
                      QStringLiteral("%1 has no state '%2'%3")
                          .arg(target.name, v.text, didYouMean(v.text, target.states.keys())));
            }
            break;
        }
    }

    void checkSetState(const EntityInfo &target, const script::Command &c,
                       const script::Argument &name, const script::Argument &value,
                       const script::Argument *seconds)
    {
        Q_UNUSED(c);
        const StateInfo *it = target.states.find(name.value.text);
        if (!it || name.value.kind != Value::Kind::String)
            return;
        if (it->element < 0 && target.type->name != u"user") {
            error(name.value.span, QStringLiteral("read-only-state"),
                  QStringLiteral("'%1' is a built-in state of %2 entities that the player "
                                 "keeps; declare a StateParameter to set your own")
                      .arg(name.value.text, target.type->name));
            return;
        }
        const Type expected = stateValueType(it->type);
        const Type given = literalType(value.value);
        if (given != Type::Unknown && given != expected)
            error(value.value.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("'%1' is a %2 parameter; the value must be %3")
                      .arg(name.value.text, lang::stateTypeName(it->type), typeWord(expected)));
        else if (it->type == StateType::Int && given == Type::Number &&
                 value.value.number != std::floor(value.value.number))
            error(value.value.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("'%1' is an int parameter; the value must be a whole number")
                      .arg(name.value.text));
        if (seconds && seconds->value.kind == Value::Kind::Number && seconds->value.number > 0 &&
            expected != Type::Number)
            error(seconds->value.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("only numeric parameters can ramp over time; '%1' is %2")
                      .arg(name.value.text, typeWord(expected)));
    }

    const StateInfo *resolveState(QStringView entityName, Span entitySpan, QStringView state,
                                  Span stateSpan)
    {
        const EntityInfo *ent = entity(entityName);
        if (!ent) {
            error(entitySpan, QStringLiteral("unknown-entity"),
                  QStringLiteral("there is no entity '%1'%2")
                      .arg(entityName, didYouMean(entityName, entityNames())));
            return nullptr;
        }
        if (!ent->type)
            return nullptr;
        const StateInfo *it = ent->states.find(state);
        if (!it) {
            QStringList names = ent->states.keys();
            names.sort();
            error(stateSpan, QStringLiteral("unknown-state"),
                  QStringLiteral("%1 has no state '%2'%3%4")
                      .arg(entityName, state, didYouMean(state, names),
                           names.isEmpty() ? QString()
                                           : QStringLiteral("; its states are %1")
                                                 .arg(names.join(QStringLiteral(", ")))));
            return nullptr;
        }
        return it;
    }

    void checkTrigger(const script::Trigger &t)
    {
        if (t.entity.kind != Value::Kind::Identifier && t.entity.kind != Value::Kind::String) {
            error(t.entity.span, QStringLiteral("wrong-arguments"),
                  QStringLiteral("the first argument names the entity to watch"));
            return;
        }
        if (t.state.kind != Value::Kind::String && t.state.kind != Value::Kind::Identifier) {
            error(t.state.span, QStringLiteral("wrong-arguments"),
                  QStringLiteral("the second argument names the state to watch, in quotes"));
            return;
        }
        const StateInfo *s = resolveState(t.entity.text, t.entity.span, t.state.text, t.state.span);
        if (!s || t.kind != script::Trigger::Kind::OnEvent)
            return;
        const Type expected = stateValueType(s->type);
        const Type given = literalType(t.value);
        if (t.value.kind == Value::Kind::Identifier && expected == Type::String) {
            Diagnostic &d = error(t.value.span, QStringLiteral("type-mismatch"),
                                  QStringLiteral("'%1' holds text; write the value in quotes")
                                      .arg(t.state.text));
            quoteFix(d, t.value);
        } else if (given != expected) {
            error(t.value.span, QStringLiteral("type-mismatch"),
                  QStringLiteral("'%1' holds %2, so it never equals %3")
                      .arg(t.state.text, typeWord(expected), t.value.display()));
        }
    }

    Type checkExpr(const script::ExprTree &tree, int index)
    {
        const Expr &e = tree.node(index);
        auto operands = [&] {
            QVarLengthArray<int, 2> ops;
            if (e.lhs >= 0)
                ops.append(e.lhs);
            if (e.rhs >= 0)
                ops.append(e.rhs);
            return ops;
        };
        switch (e.op) {
        case Expr::Op::Literal:
            return literalType(e.literal);
        case Expr::Op::State: {
            const StateInfo *s = resolveState(e.entity, e.entitySpan, e.state, e.stateSpan);
            return s ? stateValueType(s->type) : Type::Unknown;
        }
        case Expr::Op::Not:
        case Expr::Op::And:
        case Expr::Op::Or: {
            for (int operand : operands()) {
                const Type t = checkExpr(tree, operand);
                if (t != Type::Bool && t != Type::Unknown)
                    error(tree.node(operand).span, QStringLiteral("type-mismatch"),
                          QStringLiteral("'%1' needs true/false, but this is %2")
                              .arg(e.op == Expr::Op::Not ? QStringLiteral("not") : opSymbol(e.op),
                                   typeWord(t)));
            }
            return Type::Bool;
        }
        case Expr::Op::Neg:
        case Expr::Op::Add:
        case Expr::Op::Sub:
        case Expr::Op::Mul:
        case Expr::Op::Div:
        case Expr::Op::Mod:
        case Expr::Op::Lt:
        case Expr::Op::Le:
        case Expr::Op::Gt:
        case Expr::Op::Ge: {
            for (int operand : operands()) {
                const Type t = checkExpr(tree, operand);
                if (t != Type::Number && t != Type::Unknown)
                    error(tree.node(operand).span, QStringLiteral("type-mismatch"),
                          QStringLiteral("'%1' needs numbers, but this is %2")
                              .arg(script::opSymbol(e.op), typeWord(t)));
            }
            const bool comparison = e.op == Expr::Op::Lt || e.op == Expr::Op::Le ||
                                    e.op == Expr::Op::Gt || e.op == Expr::Op::Ge;
            return comparison ? Type::Bool : Type::Number;
        }
        case Expr::Op::Eq:
        case Expr::Op::Ne: {
            const Type a = checkExpr(tree, e.lhs);
            const Type b = checkExpr(tree, e.rhs);
            if (a != Type::Unknown && b != Type::Unknown && a != b)
                error(e.span, QStringLiteral("type-mismatch"),
                      QStringLiteral("this compares %1 with %2, which are never equal")
                          .arg(typeWord(a), typeWord(b)));
            return Type::Bool;
        }
        }
        return Type::Unknown;
    }

    // ---- start-link cycles --------------------------------------------------------------

    bool isInstantLeaf(const Element &e) const
    {
        if (!e.command)
            return false;
        const lang::CommandSpec *spec = m_commandSpecs[size_t(&e - m_doc.elements.data())];
        if (!spec || !spec->instant)
            return false;
        // A positional "seconds" argument above zero makes the action take time (a ramp).
        for (qsizetype k = 0; k < std::min(spec->args.size(), e.command->args.size()); ++k) {
            const script::Argument &a = e.command->args[k];
            if (a.name.isEmpty() && spec->args[k].name == u"seconds" &&
                a.value.kind == Value::Kind::Number && a.value.number > 0)
                return false;
        }
        return true;
    }

    bool hasStartOn(const Element &e) const { return m_startOn[size_t(&e - m_doc.elements.data())]; }

    void checkCycles()
    {
        const int n = int(m_doc.elements.size());
        // Whether an activity can end in the instant it begins. Elements are in document
        // order, so children follow their parent: walk backwards.
        std::vector<char> instant(size_t(n), 0);
        for (int i = n - 1; i >= 0; --i) {
            const Element &e = el(i);
            if (!e.spec || !e.spec->activity)
                continue;
            if (e.name == u"Action") {
                instant[size_t(i)] = isInstantLeaf(e);
                continue;
            }
            bool all = true;
            for (int c : e.children) {
                const Element &child = el(c);
                if (child.spec && child.spec->activity && (!instant[size_t(c)] || hasStartOn(child)))
                    all = false;
            }
            instant[size_t(i)] = all && e.name != u"Perception";
        }
        // Zero-time edges. Node 2i: element i begins (a perception: fires); 2i+1: it ends.
        struct Edge
        {
            int from, to;
            const EventRef *link; ///< the start link, or null for the plot's own structure
        };
        std::vector<Edge> edges;
        edges.reserve(size_t(3 * n));
        std::vector<int> kids;
        for (int i = 0; i < n; ++i) {
            const Element &e = el(i);
            if (!e.spec || !e.spec->activity || !m_inBody[size_t(i)])
                continue;
            if (instant[size_t(i)])
                edges.push_back({2 * i, 2 * i + 1, nullptr});
            kids.clear();
            for (int c : e.children)
                if (el(c).spec && el(c).spec->activity)
                    kids.push_back(c);
            if (e.name == u"Parallel") {
                for (int c : kids)
                    if (!hasStartOn(el(c)))
                        edges.push_back({2 * i, 2 * c, nullptr});
            } else if ((e.name == u"Sequential" || e.name == u"Task") && !kids.empty()) {
                if (!hasStartOn(el(kids.front())))
                    edges.push_back({2 * i, 2 * kids.front(), nullptr});
                for (size_t k = 0; k + 1 < kids.size(); ++k)
                    if (!hasStartOn(el(kids[k + 1])))
                        edges.push_back({2 * kids[k] + 1, 2 * kids[k + 1], nullptr});
                edges.push_back({2 * kids.back() + 1, 2 * i + 1, nullptr});
            }
            const Attribute *a = e.attribute(QStringLiteral("startOn"));
            if (!a || !a->eventRefs)
                continue;
            for (const EventRef &r : *a->eventRefs) {
                auto it = m_activities.find(r.name);
                if (it == m_activities.end() || r.hasIndex())
                    continue;
                const int src = it->second;
                const bool perception = el(src).name == u"Perception";
                if (!perception && r.point == EventRef::Point::None)
                    continue;
                const int node = !perception && r.point == EventRef::Point::End ? 2 * src + 1 : 2 * src;
                edges.push_back({node, 2 * i, &r});
            }
        }
        if (std::none_of(edges.begin(), edges.end(), [](const Edge &x) { return x.link; }))
            return; // no start link, no loop
        // Compressed adjacency.
        const int nodes = 2 * n;
        std::vector<int> first(size_t(nodes + 1), 0), target(edges.size());
        for (const Edge &x : edges)
            ++first[size_t(x.from + 1)];
        for (int v = 0; v < nodes; ++v)
            first[size_t(v + 1)] += first[size_t(v)];
        {
            std::vector<int> fill(first.begin(), first.end() - 1);
            for (const Edge &x : edges)
                target[size_t(fill[size_t(x.from)]++)] = x.to;
        }
        // Tarjan's strongly connected components, iteratively.
        std::vector<int> index(size_t(nodes), -1), low(size_t(nodes), 0), comp(size_t(nodes), -1);
        std::vector<char> onStack(size_t(nodes), 0);
        std::vector<int> stack;
        std::vector<std::pair<int, int>> work;
        int counter = 0, comps = 0;
        for (int start = 0; start < nodes; ++start) {
            if (index[size_t(start)] >= 0 || first[size_t(start)] == first[size_t(start + 1)])
                continue;
            work.assign(1, {start, first[size_t(start)]});
            index[size_t(start)] = low[size_t(start)] = counter++;
            stack.push_back(start);
            onStack[size_t(start)] = 1;
            while (!work.empty()) {
                auto &[v, next] = work.back();
                if (next < first[size_t(v + 1)]) {
                    const int w = target[size_t(next++)];
                    if (index[size_t(w)] < 0) {
                        index[size_t(w)] = low[size_t(w)] = counter++;
                        stack.push_back(w);
                        onStack[size_t(w)] = 1;
                        work.push_back({w, first[size_t(w)]});
                    } else if (onStack[size_t(w)]) {
                        low[size_t(v)] = std::min(low[size_t(v)], index[size_t(w)]);
                    }
                    continue;
                }
                const int finished = v;
                if (low[size_t(finished)] == index[size_t(finished)]) {
                    int w;
                    do {
                        w = stack.back();
                        stack.pop_back();
                        onStack[size_t(w)] = 0;
                        comp[size_t(w)] = comps;
                    } while (w != finished);
                    ++comps;
                }
                work.pop_back();
                if (!work.empty())
                    low[size_t(work.back().first)] =
                        std::min(low[size_t(work.back().first)], low[size_t(finished)]);
            }
        }
        // A component that holds a start link loops; report each component once, at its
        // first link, with the others as related places.
        QSet<int> reported;
        for (const Edge &x : edges) {
            const int c = comp[size_t(x.from)];
            if (!x.link || c != comp[size_t(x.to)] || reported.contains(c))
                continue;
            reported.insert(c);
            const Element &looped = el(x.to / 2);
            Diagnostic &d = error(x.link->span, QStringLiteral("start-cycle"),
                                  QStringLiteral("this start link closes a cycle in which no "
                                                 "time passes ('%1' starts again in the same "
                                                 "instant, forever); let something that takes "
                                                 "time happen in between or remove the link")
                                      .arg(looped.attributeValue(QStringLiteral("name"), looped.name.toString())));
            for (const Edge &y : edges)
                if (y.link && y.link != x.link && comp[size_t(y.from)] == c && comp[size_t(y.to)] == c)
                    related(d, y.link->span, QStringLiteral("part of the same cycle"));
        }
    }

    const Document &m_doc;
    const lang::Registry &m_registry;
    const ValidatorOptions &m_options;
    Diagnostics m_diags;
    SmallMap<EntityInfo> m_entities;
    std::unordered_map<QStringView, int, NameHash> m_activities;
    std::vector<char> m_inBody;
    std::vector<const Attribute *> m_startOn;             ///< per element
    std::vector<const lang::CommandSpec *> m_commandSpecs; ///< per Action, once checked
};

} // namespace

Validator::Validator(const lang::Registry &registry) : m_registry(registry) {}

Diagnostics Validator::validate(const Document &document, const ValidatorOptions &options) const
{
    return Checker(document, m_registry, options).run();
}

CheckResult checkFile(const QString &path, const ResourceLocator *resources)
{
    CheckResult r;
    r.document = Parser().parseFile(path);
    r.diagnostics = Validator().validate(*r.document, {resources});
    return r;
}

CheckResult checkText(const QString &text, const QString &fileName, const ResourceLocator *resources)
{
    CheckResult r;
    r.document = Parser().parseText(text, fileName);
    r.diagnostics = Validator().validate(*r.document, {resources});
    return r;
}

} // namespace mpml3d
