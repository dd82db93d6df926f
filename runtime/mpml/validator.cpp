#include "validator.h"

#include "formats/characterloader.h"
#include "formats/resourcecache.h"
#include "speech/synthesizer.h"

#include <QFileInfo>

#include "checker.h"

namespace mpml3d {

namespace detail {

Diagnostics Checker::run(OmittedDiagnostics *omitted)
{
    m_diags.addAll(m_doc.diagnostics, m_doc.omittedDiagnostics);
    if (!m_doc.elements.empty()) {
        checkStructure();
        checkElements(0, m_doc.elements.size());
        checkCycles();
        checkReach();
    }
    return m_diags.take(omitted);
}

Diagnostic &Checker::add(Severity severity, Span span, const QString &code, const QString &message)
{
    Diagnostic d;
    d.range = m_doc.range(span);
    d.severity = severity;
    d.code = code;
    d.message = message;
    return m_diags.add(std::move(d));
}

Diagnostic &Checker::error(Span span, const QString &code, const QString &message)
{
    return add(Severity::Error, span, code, message);
}

void Checker::related(Diagnostic &d, Span span, const QString &message)
{
    d.related.append({m_doc.range(span), message});
}

void Checker::renameFix(Diagnostic &d, const QString &title, const QList<Span> &spans,
                        const QString &to)
{
    Fix fix{title, {}};
    for (const Span &s : spans)
        fix.edits.append({m_doc.range(s), to});
    d.fix = fix;
}

Span Checker::trimmedText(const Element &e) const
{
    qsizetype b = 0, n = e.text.size();
    while (b < n && e.text[b].isSpace())
        ++b;
    while (n > b && e.text[n - 1].isSpace())
        --n;
    return m_doc.textSpan(e, {b, n});
}

QStringList Checker::allowedParents(QStringView child) const
{
    QStringList parents;
    for (const lang::ElementSpec &s : m_registry.elements())
        if (s.children.contains(child)) parents << QStringLiteral("<%1>").arg(s.name);
    return parents;
}

void Checker::prefetch(size_t i, size_t to) const
{
    // What checking an element reads: the element, its attributes, its start tag (their
    // names and values), its command. In a large document they are far apart, and fetched
    // one after the other they cost a wait each. The element comes first; what it points
    // to, once it is here.
    const Element *elements = m_doc.elements.data();
    if (i + 2 * kAhead < to) {
        __builtin_prefetch(elements + i + 2 * kAhead);
        __builtin_prefetch(reinterpret_cast<const char *>(elements + i + 2 * kAhead) + 64);
    }
    if (i + kAhead < to) {
        const Element &e = elements[i + kAhead];
        __builtin_prefetch(e.attributes.data());
        const qsizetype size = m_doc.text.size();
        __builtin_prefetch(m_doc.text.constData() +
                           std::clamp<qsizetype>(e.startTag.begin, 0, size));
        __builtin_prefetch(m_doc.text.constData() +
                           std::clamp<qsizetype>(e.startTag.begin + 32, 0, size));
        if (e.command) __builtin_prefetch(e.command);
    }
    if (i + kAhead / 2 < to) {
        const Element &e = elements[i + kAhead / 2];
        for (const Attribute &a : e.attributes) {
            if (a.eventRefs) __builtin_prefetch(a.eventRefs->data());
            if (a.condition) __builtin_prefetch(a.condition->nodes.data());
        }
        if (e.command) __builtin_prefetch(e.command->args.data());
    }
}

void Checker::checkStructure()
{
    const size_t n = m_doc.elements.size();
    m_flags.assign(n, 0);
    m_kinds.assign(n, lang::ElementKind::Unknown);
    m_parents.resize(n);
    m_wordCounts.assign(n, -1);
    EntityInfo scene;
    scene.name = u"scene";
    scene.type = m_registry.entityType(QStringLiteral("scene"));
    scene.index = 0;
    m_entities.insert(scene.name, scene);
    // First what each element is on its own, read from the elements (on a large document
    // they are far apart in memory), with the entities and the named activities in
    // document order.
    struct Found
    {
        PooledVector<int> entities;
        PooledVector<Named> named;
    };
    Found found;
    {
        const Element *elements = m_doc.elements.data();
        const size_t to = n;
        for (size_t i = 0; i < to; ++i) {
            if (i + 2 * kAhead < to) __builtin_prefetch(elements + i + 2 * kAhead);
            if (i + kAhead < to) __builtin_prefetch(elements[i + kAhead].attributes.data());
            const Element &e = elements[i];
            m_parents[i] = e.parent;
            const lang::ElementKind kind = e.spec ? e.spec->kind : lang::ElementKind::Unknown;
            m_kinds[i] = kind;
            uint8_t flags = e.spec ? 0 : Unknown;
            if (e.spec && e.spec->activity) {
                flags |= Activity;
                const Attribute *nameAttr = nullptr;
                for (const Attribute &a : e.attributes) {
                    if (a.isNamed(u"startOn")) flags |= StartOn;
                    if (a.isNamed(u"name")) nameAttr = &a;
                }
                if (nameAttr && script::isName(nameAttr->value))
                    found.named.push_back(
                        {int(i), nameAttr, nameAttr->value, NameHash{}(nameAttr->value)});
            }
            m_flags[i] = flags;
            if (kind == lang::ElementKind::Entity) found.entities.push_back(int(i));
        }
    }
    // Then where each one is, from the compact arrays: parents come before their children.
    // Elements inside an unknown element are not checked: their content means nothing to
    // this player.
    for (size_t i = 0; i < n; ++i) {
        const int p = m_parents[i];
        if (p < 0) continue;
        const uint8_t parent = m_flags[size_t(p)];
        if ((parent & InBody) || m_kinds[size_t(p)] == lang::ElementKind::Body)
            m_flags[i] |= InBody;
        if (parent & (Unchecked | Unknown)) m_flags[i] |= Unchecked;
    }
    for (int i : found.entities)
        collectEntity(i);
    // The index of activities (those in the body), sized once and to fit.
    PooledVector<const Named *> named;
    named.reserve(found.named.size());
    for (const Named &candidate : found.named)
        if (m_flags[size_t(candidate.element)] & InBody) named.push_back(&candidate);
    auto index = std::make_shared<NameIndex>();
    index->reserve(named.size());
    m_activities = index;
    for (size_t k = 0; k < named.size(); ++k) {
        // The index is larger than the cache: ask for the slot a few names ahead.
        if (k + 8 < named.size()) index->prefetch(named[k + 8]->hash);
        collectActivity(*named[k], *index);
    }
}

void Checker::checkElement(const Element &e)
{
    const Element *parent = e.parent >= 0 ? &el(e.parent) : nullptr;
    if (!e.spec) {
        // Past the diagnostics a file reports, only counted: no suggestion is looked for.
        if (const SourceRange where = m_doc.range(e.nameSpan); m_diags.omits(where.start.offset)) {
            m_diags.omit(Severity::Error, where);
            return;
        }
        const QStringList candidates =
            parent && parent->spec ? parent->spec->children : m_registry.elementNames();
        QString suggestion = closestMatch(e.name, candidates);
        if (suggestion.isEmpty()) suggestion = closestMatch(e.name, m_registry.elementNames());
        Diagnostic &d =
            error(e.nameSpan, QStringLiteral("unknown-element"),
                  QStringLiteral("unknown element <%1>%2")
                      .arg(e.name, suggestion.isEmpty()
                                       ? QString()
                                       : QStringLiteral(" (did you mean <%1>?)").arg(suggestion)));
        if (!suggestion.isEmpty()) {
            QList<Span> spans{e.nameSpan};
            if (e.endTag.begin != e.startTag.begin)
                spans.append({e.endTag.begin + 2, e.endTag.begin + 2 + e.name.size()});
            renameFix(d, QStringLiteral("Rename to <%1>").arg(suggestion), spans, suggestion);
        }
        return;
    }
    if (!parent) {
        if (!e.is(lang::ElementKind::MPML3D))
            error(e.nameSpan, QStringLiteral("misplaced-element"),
                  QStringLiteral("the document element must be <MPML3D>, not <%1>").arg(e.name));
    } else if (parent->spec && !parent->spec->allowsChild(*e.spec)) {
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
}

void Checker::checkAttributes(const Element &e)
{
    auto attributeNames = [&] {
        QStringList names;
        for (const lang::AttributeSpec &s : e.spec->attributes)
            names << s.name;
        return names;
    };
    for (const Attribute &a : e.attributes) {
        // xsi:noNamespaceSchemaLocation and the like are for schema-aware editors; XSD
        // validators accept them everywhere, and so does this one.
        if (!a.spec && a.name.startsWith(u"xsi:")) continue;
        if (!a.spec) {
            const QStringList names = attributeNames();
            const QString suggestion = closestMatch(a.name, names);
            Diagnostic &d =
                error(a.nameSpan, QStringLiteral("unknown-attribute"),
                      QStringLiteral("<%1> has no attribute '%2'%3")
                          .arg(e.name, a.name,
                               suggestion.isEmpty()
                                   ? (names.isEmpty() ? QString()
                                                      : QStringLiteral("; it takes %1")
                                                            .arg(names.join(QStringLiteral(", "))))
                                   : QStringLiteral(" (did you mean '%1'?)").arg(suggestion)));
            if (!suggestion.isEmpty())
                renameFix(d, QStringLiteral("Rename to '%1'").arg(suggestion), {a.nameSpan},
                          suggestion);
            continue;
        }
        checkValue(e, a);
    }
    for (const lang::AttributeSpec &s : e.spec->attributes)
        if (s.required && std::none_of(e.attributes.begin(), e.attributes.end(),
                                       [&](const Attribute &a) { return a.spec == &s; }))
            error(e.nameSpan, QStringLiteral("missing-attribute"),
                  QStringLiteral("<%1> needs the '%2' attribute: %3").arg(e.name, s.name, s.doc));
}

void Checker::invalidValue(const Attribute &a, const QString &message)
{
    error(a.valueSpan, QStringLiteral("invalid-value"), message);
}

void Checker::checkValue(const Element &e, const Attribute &a)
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
            invalidValue(a, QStringLiteral("%1 must be a whole number, not '%2'%3")
                                .arg(a.name, v, numberHint(v)));
        break;
    case ValueType::Number:
        if (!parseNumber(v))
            invalidValue(
                a, QStringLiteral("%1 must be a number, not '%2'%3").arg(a.name, v, numberHint(v)));
        break;
    case ValueType::Weight: {
        double w = 0;
        if (!parseNumber(v, &w) || w < 0)
            invalidValue(a, QStringLiteral("%1 must be a number of 0 or more, not '%2'%3")
                                .arg(a.name, v, numberHint(v)));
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

void Checker::checkTypedValue(Span span, QStringView type, QStringView v, const QString &what)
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
              QStringLiteral("the %1 of %2 %3 parameter must be %4, not '%5'%6")
                  .arg(what, type == u"int" ? QStringLiteral("an") : QStringLiteral("a"), type,
                       problem, v, type == u"bool" ? QString() : numberHint(v)));
}

void Checker::collectEntity(int i)
{
    const Element &e = el(i);
    const Attribute *nameAttr = e.attribute(QStringLiteral("name"));
    const Attribute *typeAttr = e.attribute(QStringLiteral("type"));
    if (!nameAttr || !script::isName(nameAttr->value)) return;
    const QStringView name = nameAttr->value;
    if (name == u"scene" || name == u"camera") {
        error(nameAttr->valueSpan, QStringLiteral("reserved-name"),
              QStringLiteral("'%1' is a reserved name (%2); choose another entity name")
                  .arg(name, name == u"scene" ? QStringLiteral("the scene itself")
                                              : QStringLiteral("the viewer's camera")));
        return;
    }
    if (const EntityInfo *existing = m_entities.find(name)) {
        const Element &first = el(existing->element);
        Diagnostic &d = error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                              QStringLiteral("there is already an entity named '%1'").arg(name));
        related(d, first.attribute(QStringLiteral("name"))->valueSpan,
                QStringLiteral("'%1' first declared here").arg(name));
        return;
    }
    EntityInfo info;
    info.name = name;
    info.element = i;
    info.index = int(m_entities.items().size());
    info.type = typeAttr ? m_registry.entityType(typeAttr->value) : nullptr;
    if (info.type && !info.type->declarable) info.type = nullptr;
    if (info.type)
        for (const lang::StateSpec &s : info.type->states)
            info.states.insert(s.name, {s.type, -1, s.writable, int(info.states.items().size())});
    referAs(plot::Use::Definition, i, nameAttr->valueSpan, plot::Target::Entity, info.index);
    checkEntityChildren(e, info);
    m_entities.insert(name, info);
}

void Checker::checkCharacter(const Element &e, EntityInfo &info)
{
    // The resourcePath: the attribute, or a Property of that name, which the player lets
    // override it.
    const Attribute *rp = e.attribute(QStringLiteral("resourcePath"));
    QString path = rp ? rp->value.toString() : QString();
    Span span = rp ? rp->valueSpan : e.nameSpan;
    for (int c : e.children) {
        const Element &child = el(c);
        if (child.is(lang::ElementKind::Property) &&
            child.attributeValue(QStringLiteral("name")) == u"resourcePath") {
            path = child.text.trimmed().toString();
            span = trimmedText(child);
        }
    }
    using Kind = CharacterLookup::Kind;
    const CharacterLookup found = m_options.resources->lookupCharacter(path, m_doc.fileName);
    switch (found.kind) {
    case Kind::Outside:
        error(span, QStringLiteral("resource-outside"),
              QStringLiteral("resourcePath '%1' points to %2, outside the document's folder and "
                             "the shipped characters; nothing is loaded from there: put the "
                             "character folder beside the script (or below it)")
                  .arg(path, found.pointsTo));
        return;
    case Kind::Leaves:
        add(Severity::Warning, span, QStringLiteral("resource-leaves-folder"),
            QStringLiteral("resourcePath '%1' leaves the document's folder: it points to %2")
                .arg(path, found.pointsTo));
        break;
    case Kind::Missing: {
        QStringList looked;
        if (!m_doc.fileName.isEmpty()) looked << QStringLiteral("beside the script");
        looked += m_options.resources->characterDirs();
        add(Severity::Warning, span, QStringLiteral("missing-resource"),
            QStringLiteral("no character folder '%1' found (looked %2); the default "
                           "character stands in")
                .arg(path, looked.join(QStringLiteral(", "))));
        // The stand-in is for playback: the gestures the script means are its character's.
        add(Severity::Note, span, QStringLiteral("unchecked-gestures"),
            QStringLiteral("the gestures, adverbs and phases of %1 are not checked, since its "
                           "character is not there")
                .arg(info.name));
        return;
    }
    case Kind::Default:
    case Kind::Found:
        break;
    }
    if (found.folder.isEmpty()) return;
    // Only the outline: gesture names, adverbs and phases are all a script can name.
    formats::FormatErrors errors;
    std::shared_ptr<const anim::GestureCatalog> catalog;
    if (m_options.cache) {
        catalog = m_options.cache->catalog(found.folder, errors);
    } else if (auto read = std::make_shared<anim::GestureCatalog>();
               formats::loadCatalogOutline(found.folder, *read, errors)) {
        catalog = std::move(read);
    }
    if (catalog) {
        info.catalog = std::move(catalog);
        info.characterName = QFileInfo(found.folder).fileName();
    } else {
        error(span, QStringLiteral("character-load"),
              QStringLiteral("the character in %1 cannot be loaded: %2")
                  .arg(found.folder, errors.isEmpty() ? QStringLiteral("unknown error")
                                                      : errors.first().toString()));
    }
}

void Checker::checkVoice(const Element &property, QStringView voice)
{
    if (speech::voiceKnown(voice.toString()) != 0) return; // known, or no espeak-ng to ask
    // A suggestion for the voice or language before the variant (`en` of `en+f3`).
    const qsizetype plus = voice.indexOf(u'+');
    const QStringView base = plus < 0 ? voice : voice.left(plus);
    const QStringList languages = speech::voiceLanguages();
    QString suggestion = closestMatch(base, languages);
    if (!suggestion.isEmpty() && plus >= 0) suggestion += voice.mid(plus);
    // The voices that exist: the languages (the first of them, and how many more), each
    // with a variant if wanted.
    constexpr qsizetype kListed = 24;
    QString existing;
    if (!languages.isEmpty()) {
        existing = QStringLiteral("; the voices that exist are the languages ") +
                   languages.mid(0, kListed).join(QStringLiteral(", "));
        if (languages.size() > kListed)
            existing += QStringLiteral(" and %1 more (espeak-ng --voices lists them)")
                            .arg(languages.size() - kListed);
        existing += QStringLiteral(", each optionally with a variant such as +f3 or +m1");
    }
    add(Severity::Warning, trimmedText(property), QStringLiteral("unknown-voice"),
        QStringLiteral("espeak-ng has no voice '%1'%2; the entity's speech would be silent, "
                       "its words timed at an estimate of 0.3 s each%3")
            .arg(voice,
                 suggestion.isEmpty() || suggestion == voice
                     ? QStringLiteral(" (voices are e.g. en, en+f3, en-us+m1)")
                     : QStringLiteral(" (did you mean '%1'?)").arg(suggestion),
                 existing));
}

void Checker::checkEntityChildren(const Element &e, EntityInfo &info)
{
    const QString typeName = info.type ? info.type->name : QString();
    if (info.type && info.type->usesResource && m_options.resources) checkCharacter(e, info);
    for (int c : e.children) {
        const Element &child = el(c);
        if (child.is(lang::ElementKind::Property) && info.type) {
            const QString name = child.attributeValue(QStringLiteral("name"));
            const Attribute *nameAttr = child.attribute(QStringLiteral("name"));
            if (!nameAttr) continue;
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
            if (name == u"voice" && typeName == u"human") checkVoice(child, value);
        } else if (child.is(lang::ElementKind::StateParameter)) {
            const Attribute *nameAttr = child.attribute(QStringLiteral("name"));
            const Attribute *typeAttr = child.attribute(QStringLiteral("type"));
            if (!nameAttr || !typeAttr || !script::isName(nameAttr->value)) continue;
            const QStringView name = nameAttr->value;
            if (const StateInfo *found = info.states.find(name)) {
                const StateInfo &existing = *found;
                Diagnostic &d =
                    error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                          existing.element < 0 ? QStringLiteral("'%1' is a built-in state of %2 "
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
            const int index = int(info.states.items().size());
            info.states.insert(name, {type, c, false, index});
            referAs(plot::Use::Definition, c, nameAttr->valueSpan, plot::Target::State, info.index,
                    index);
        }
    }
    // Adverb bindings read parameters declared anywhere in the entity.
    for (int c : e.children) {
        const Element &child = el(c);
        if (!child.is(lang::ElementKind::AdverbBinding)) continue;
        const Attribute *p = child.attribute(QStringLiteral("parameter"));
        if (!p) continue;
        const StateInfo *it = info.states.find(p->value);
        if (it && it->element >= 0)
            referAs(plot::Use::AdverbBinding, c, p->valueSpan, plot::Target::State, info.index,
                    it->index);
        if (!it || it->element < 0) {
            QStringList params;
            for (const auto &[key, state] : info.states.items())
                if (state.element >= 0) params << key.toString();
            error(p->valueSpan, QStringLiteral("unresolved-reference"),
                  QStringLiteral("%1 has no state parameter '%2'%3; declare it with "
                                 "<StateParameter name=\"%2\" type=\"float\" value=\"0\"/>")
                      .arg(info.name, p->value, didYouMean(p->value, params)));
        } else if (it->type != StateType::Float && it->type != StateType::Int) {
            error(p->valueSpan, QStringLiteral("type-mismatch"),
                  QStringLiteral("adverbs are numbers, but '%1' is a %2 parameter")
                      .arg(p->value, lang::stateTypeName(it->type)));
        }
        // The gesture and adverb, against the character's catalog.
        const Attribute *g = child.attribute(QStringLiteral("gesture"));
        const Attribute *a = child.attribute(QStringLiteral("adverb"));
        if (!info.catalog || !g) continue;
        const QStringList gestures = info.gestureNames();
        const anim::GestureDefinition *gesture = info.gesture(g->value);
        if (!gesture) {
            error(g->valueSpan, QStringLiteral("unknown-gesture"),
                  QStringLiteral("the character '%1' has no gesture '%2'%3; it has %4")
                      .arg(info.characterName, g->value, didYouMean(g->value, gestures),
                           gestures.join(", ")));
            continue;
        }
        if (!a) continue;
        QStringList adverbs;
        for (const anim::AdverbDimension &d : gesture->adverbs)
            adverbs << QString::fromStdString(d.name);
        if (!adverbs.contains(a->value.toString()))
            error(a->valueSpan, QStringLiteral("unknown-adverb"),
                  QStringLiteral("gesture '%1' has no adverb '%2'%3; %4")
                      .arg(g->value, a->value, didYouMean(a->value, adverbs),
                           adverbs.isEmpty() ? QStringLiteral("it has none")
                                             : QStringLiteral("it has ") + adverbs.join(", ")));
    }
}

void Checker::collectActivity(const Named &named, NameIndex &index)
{
    const QStringView name = named.value;
    if (auto found = index.find(name, named.hash); found != index.end()) {
        const Attribute *nameAttr = named.name;
        const Element &first = el(found->second);
        Diagnostic &d = error(nameAttr->valueSpan, QStringLiteral("duplicate-name"),
                              QStringLiteral("the name '%1' is already used by the <%2> "
                                             "at line %3; activity names must be unique")
                                  .arg(name, first.name)
                                  .arg(m_doc.range(first.startTag).start.line));
        related(d, first.attribute(QStringLiteral("name"))->valueSpan,
                QStringLiteral("'%1' first defined here").arg(name));
        return;
    }
    index.emplace(name, named.element, named.hash);
    referAs(plot::Use::Definition, named.element, named.name->valueSpan,
            m_kinds[size_t(named.element)] == lang::ElementKind::Perception
                ? plot::Target::Perception
                : plot::Target::Activity,
            named.element);
}

QStringList Checker::activityNames(const std::function<bool(const Element &)> &filter) const
{
    QStringList names;
    m_activities->forEach([&](QStringView name, int index) {
        if (!filter || filter(el(index))) names << name.toString();
    });
    names.sort();
    return names;
}

QStringList Checker::entityNames() const
{
    QStringList names = m_entities.keys();
    names.sort();
    return names;
}

const EntityInfo *Checker::entity(QStringView name) const
{
    return m_entities.find(name);
}

} // namespace detail

using detail::Checker;

Validator::Validator(const lang::Registry &registry) : m_registry(registry) {}

Diagnostics Validator::validate(const Document &document, const ValidatorOptions &options,
                                OmittedDiagnostics *omitted) const
{
    return Checker(document, m_registry, options).run(omitted);
}

CheckResult Validator::check(std::shared_ptr<const Document> document,
                             const ValidatorOptions &options) const
{
    CheckResult r;
    Checker checker(*document, m_registry, options);
    if (options.plot) checker.recordPlot();
    r.diagnostics = checker.run(&r.omitted);
    if (options.plot) r.plot = checker.plot(document);
    r.document = std::move(document);
    return r;
}

qsizetype CheckResult::count(Severity severity) const
{
    qsizetype n = omitted.count(severity);
    const qsizetype shown = diagnostics.size() - (omitted.count() > 0 && !diagnostics.isEmpty());
    for (qsizetype i = 0; i < shown; ++i)
        n += diagnostics[i].severity == severity;
    return n;
}

CheckResult checkFile(const QString &path, const ResourceLocator *resources,
                      formats::ResourceCache *cache)
{
    ValidatorOptions options;
    options.resources = resources;
    options.cache = cache;
    return Validator().check(Parser().parseFile(path), options);
}

CheckResult checkText(const QString &text, const QString &fileName,
                      const ResourceLocator *resources, formats::ResourceCache *cache)
{
    ValidatorOptions options;
    options.resources = resources;
    options.cache = cache;
    return Validator().check(Parser().parseText(text, fileName), options);
}

} // namespace mpml3d
