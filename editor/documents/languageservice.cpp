#include "languageservice.h"

#include "anim/catalog.h"
#include "formats/resourcecache.h"
#include "mpml/document.h"
#include "mpml/registry.h"
#include "mpml/resources.h"
#include "plot/plot.h"
#include "speech/synthesizer.h"
#include "speech/words.h"

#include <QFileInfo>
#include <QRegularExpression>

namespace mpml3d::editor {

using lang::Registry;
using Kind = CompletionItem::Kind;

namespace {

bool isNameChar(QChar c)
{
    return c.isLetterOrNumber() || c == u'_' || c == u'-';
}

/// The first sentence of a doc text, for the one-line detail of a proposal.
QString firstSentence(const QString &doc)
{
    const qsizetype dot = doc.indexOf(QStringLiteral(". "));
    return dot < 0 ? doc : doc.left(dot + 1);
}

/// Where in the XML the offset is, found by a forgiving scan of the text before it (the
/// text being typed is rarely well-formed).
struct Context
{
    enum Where { None, Comment, TagName, ClosingTag, AttributeName, AttributeValue, Text };
    Where where = None;
    QString element;       ///< the tag's element (attributes), or the element the text is in
    QString parent;        ///< for TagName: the element the new one goes in
    QString attribute;     ///< for AttributeValue
    QStringList present;   ///< attributes already in the tag
    qsizetype begin = 0;   ///< where the typed prefix (or the value, or the text) begins
    QString parentTag;     ///< the start tag of the enclosing element (its attributes)
    QString enclosingType; ///< for a Property: the type of the Entity it is in
    QString entityName;    ///< for children of an Entity: its name
};

struct Open
{
    QString name;
    qsizetype tagBegin, tagEnd; ///< the start tag, [begin, end)
};

QString attributeIn(QStringView tag, QStringView name)
{
    static const QRegularExpression re(
        QStringLiteral("([A-Za-z_][\\w.-]*)\\s*=\\s*(?:\"([^\"]*)\"|'([^']*)')"));
    auto it = re.globalMatch(tag);
    while (it.hasNext()) {
        const auto m = it.next();
        if (m.capturedView(1) == name)
            return m.capturedLength(2) || m.capturedStart(3) < 0 ? m.captured(2) : m.captured(3);
    }
    return {};
}

/// Reads a tag from `i` (at '<') up to `limit`: its attributes, and where it ends (-1 if
/// it does not end before the limit, i.e. the offset is inside it).
Context analyzeTag(const QString &text, qsizetype i, qsizetype limit)
{
    Context c;
    qsizetype k = i + 1;
    if (k < limit && text[k] == u'/') {
        c.where = Context::ClosingTag;
        c.begin = k + 1;
        return c;
    }
    const qsizetype nameBegin = k;
    while (k < limit && isNameChar(text[k]))
        ++k;
    c.element = text.mid(nameBegin, k - nameBegin);
    if (k == limit) {
        c.where = Context::TagName;
        c.begin = nameBegin;
        return c;
    }
    while (k < limit) {
        while (k < limit && text[k].isSpace())
            ++k;
        const qsizetype attrBegin = k;
        while (k < limit && (isNameChar(text[k]) || text[k] == u'.'))
            ++k;
        const QString attr = text.mid(attrBegin, k - attrBegin);
        if (k == limit) {
            c.where = Context::AttributeName;
            c.begin = attrBegin;
            return c;
        }
        if (!attr.isEmpty()) c.present << attr;
        while (k < limit && text[k].isSpace())
            ++k;
        if (k < limit && text[k] == u'=') {
            ++k;
            while (k < limit && text[k].isSpace())
                ++k;
            if (k < limit && (text[k] == u'"' || text[k] == u'\'')) {
                const QChar quote = text[k];
                const qsizetype close = text.indexOf(quote, k + 1);
                if (close < 0 || close >= limit) {
                    c.where = Context::AttributeValue;
                    c.attribute = attr;
                    c.begin = k + 1;
                    return c;
                }
                k = close + 1;
                continue;
            }
        }
        if (attr.isEmpty()) ++k; // '/', a stray character
    }
    c.where = Context::AttributeName;
    c.begin = limit;
    return c;
}

Context analyze(const QString &text, qsizetype offset)
{
    offset = std::clamp<qsizetype>(offset, 0, text.size());
    std::vector<Open> stack;
    qsizetype i = 0, textBegin = 0;
    auto fill = [&](Context &c) {
        if (!stack.empty()) {
            const Open &top = stack.back();
            c.parentTag = text.mid(top.tagBegin, top.tagEnd - top.tagBegin);
            if (c.where == Context::TagName || c.where == Context::ClosingTag)
                c.parent = top.name;
            else if (c.where == Context::Text)
                c.element = top.name;
        }
        // The Entity around (for properties, states and bindings).
        for (auto it = stack.rbegin(); it != stack.rend(); ++it)
            if (it->name == u"Entity") {
                const QStringView tag =
                    QStringView(text).mid(it->tagBegin, it->tagEnd - it->tagBegin);
                c.enclosingType = attributeIn(tag, u"type");
                c.entityName = attributeIn(tag, u"name");
                break;
            }
        return c;
    };
    while (i < offset) {
        if (text[i] != u'<') {
            ++i;
            continue;
        }
        auto skipTo = [&](const char *end, qsizetype from) {
            const qsizetype e = text.indexOf(QLatin1String(end), from);
            return e < 0 ? qsizetype(-1) : e + qsizetype(qstrlen(end));
        };
        if (text.mid(i, 4) == u"<!--") {
            const qsizetype e = skipTo("-->", i + 4);
            if (e < 0 || e > offset) {
                Context c;
                c.where = Context::Comment;
                return c;
            }
            i = e;
            continue;
        }
        if (text.mid(i, 9) == u"<![CDATA[") {
            const qsizetype e = skipTo("]]>", i + 9);
            if (e < 0 || e > offset) {
                Context c;
                c.where = Context::Text;
                c.begin = i + 9;
                return fill(c);
            }
            i = e;
            continue;
        }
        if (text.mid(i, 2) == u"<?" || text.mid(i, 2) == u"<!") {
            const qsizetype e = text.indexOf(u'>', i);
            if (e < 0 || e >= offset) return {};
            i = e + 1;
            continue;
        }
        // A tag: find its end outside quotes.
        qsizetype k = i + 1;
        QChar quote;
        while (k < offset && (!quote.isNull() || text[k] != u'>')) {
            if (quote.isNull() && (text[k] == u'"' || text[k] == u'\''))
                quote = text[k];
            else if (text[k] == quote)
                quote = QChar();
            ++k;
        }
        if (k >= offset) {
            Context c = analyzeTag(text, i, offset);
            return fill(c);
        }
        const QStringView tag = QStringView(text).mid(i, k + 1 - i);
        if (tag.startsWith(u"</")) {
            const QString name = tag.mid(2).trimmed().chopped(1).trimmed().toString();
            while (!stack.empty()) {
                const bool match = stack.back().name == name;
                stack.pop_back();
                if (match) break;
            }
        } else if (!tag.endsWith(u"/>")) {
            qsizetype n = 1;
            while (n < tag.size() && isNameChar(tag[n]))
                ++n;
            stack.push_back({tag.mid(1, n - 1).toString(), i, k + 1});
        }
        i = k + 1;
        textBegin = i;
    }
    Context c;
    c.where = Context::Text;
    c.begin = textBegin;
    return fill(c);
}

/// The names a document declares.
struct Names
{
    struct Entity
    {
        QString name, type, resourcePath;
        QStringList states; ///< StateParameter names
    };
    QList<Entity> entities;
    QStringList tasks, perceptions, actions; ///< named activities by kind

    explicit Names(const Document *doc)
    {
        if (!doc) return;
        for (const Element &e : doc->elements) {
            const QString name = e.attributeValue(QStringLiteral("name"));
            if (e.is(lang::ElementKind::Entity)) {
                Entity x{name,
                         e.attributeValue(QStringLiteral("type")),
                         e.attributeValue(QStringLiteral("resourcePath")),
                         {}};
                for (int c : e.children)
                    if (doc->element(c).is(lang::ElementKind::StateParameter))
                        x.states << doc->element(c).attributeValue(QStringLiteral("name"));
                if (!name.isEmpty()) entities << x;
            } else if (name.isEmpty()) {
                continue;
            } else if (e.is(lang::ElementKind::Task)) {
                tasks << name;
            } else if (e.is(lang::ElementKind::Perception)) {
                perceptions << name;
            } else if (e.spec && e.spec->activity) {
                actions << name;
            }
        }
    }

    const Entity *entity(QStringView name) const
    {
        for (const Entity &e : entities)
            if (e.name == name) return &e;
        return nullptr;
    }
    /// The entity's type spec; `scene` is the implicit scene entity.
    const lang::EntityTypeSpec *typeOf(QStringView name) const
    {
        if (name == u"scene") return Registry::builtin().entityType(u"scene");
        const Entity *e = entity(name);
        return e ? Registry::builtin().entityType(e->type) : nullptr;
    }
};

void add(Completion &c, const QString &label, Kind kind, const QString &detail = {},
         QString insert = {})
{
    for (const CompletionItem &i : c.items)
        if (i.label == label) return;
    c.items << CompletionItem{label, insert.isEmpty() ? label : insert, detail, kind};
}

/// Keeps the items that start with the prefix (case-insensitive), in their order.
void filter(Completion &c)
{
    if (c.prefix.isEmpty()) return;
    QList<CompletionItem> kept;
    for (const CompletionItem &i : c.items)
        if (i.label.startsWith(c.prefix, Qt::CaseInsensitive)) kept << i;
    c.items = kept;
}

/// The state names of an entity: its type's built-in states and its StateParameters.
QStringList statesOf(const Names &names, QStringView entity)
{
    QStringList out;
    if (const lang::EntityTypeSpec *t = names.typeOf(entity))
        for (const lang::StateSpec &s : t->states)
            out << s.name;
    if (const Names::Entity *e = names.entity(entity)) out += e->states;
    return out;
}

/// Where a command's argument text stands at its end: the argument index, whether a
/// string is open (and where its content begins), a named argument's name.
struct ArgState
{
    int index = 0;
    bool inString = false;
    qsizetype stringBegin = 0; ///< within the argument text
    QString name;              ///< `name=` of the current argument
    qsizetype segmentBegin = 0;
    QStringList given; ///< names of the named arguments before it
    QString firstString;
};

ArgState argState(QStringView args)
{
    ArgState s;
    for (qsizetype k = 0; k < args.size(); ++k) {
        const QChar ch = args[k];
        if (s.inString) {
            if (ch == u'\\') {
                ++k;
            } else if (ch == u'"') {
                s.inString = false;
                if (s.index == 0 && s.firstString.isNull())
                    s.firstString = args.mid(s.stringBegin, k - s.stringBegin).toString();
            }
            continue;
        }
        if (ch == u'"') {
            s.inString = true;
            s.stringBegin = k + 1;
        } else if (ch == u',') {
            if (!s.name.isEmpty()) s.given << s.name;
            ++s.index;
            s.name.clear();
            s.segmentBegin = k + 1;
        } else if (ch == u'=') {
            s.name = args.mid(s.segmentBegin, k - s.segmentBegin).trimmed().toString();
        }
    }
    return s;
}

} // namespace

LanguageService::LanguageService(const ResourceLocator *resources, formats::ResourceCache *cache)
    : m_ownResources(resources ? nullptr : std::make_shared<const ResourceLocator>()),
      m_resources(resources ? resources : m_ownResources.get()),
      m_ownCache(cache ? nullptr : std::make_shared<formats::ResourceCache>()),
      m_cache(cache ? cache : m_ownCache.get())
{
}

QList<Occurrence> occurrences(const plot::Plot &plot)
{
    QList<Occurrence> out;
    const Document &doc = *plot.document();
    out.reserve(qsizetype(plot.references().size()));
    for (const plot::Reference &r : plot.references()) {
        const QString name = plot.targetName(r);
        Occurrence o;
        switch (r.target) {
        case plot::Target::Entity:
        case plot::Target::Manager: // a task's manager: the entity's
            o.key = QStringLiteral("entity:") + name;
            o.label = QStringLiteral("entity ") + name;
            break;
        case plot::Target::State:
            o.key = QStringLiteral("state:") + name;
            o.label = QStringLiteral("state ") + name;
            break;
        case plot::Target::Activity:
        case plot::Target::Perception:
            o.key = QStringLiteral("name:") + name;
            o.label = doc.element(r.index).name.toString().toLower() + u' ' + name;
            break;
        }
        o.begin = r.span.begin;
        o.end = r.span.end;
        o.definition = r.isDefinition();
        out << o;
    }
    return out;
}

const Occurrence *occurrenceAt(const QList<Occurrence> &all, qsizetype index)
{
    for (const Occurrence &o : all)
        if (index >= o.begin && index <= o.end) return &o;
    return nullptr;
}

namespace {

/// The gesture catalog of a human entity's character (its outline: names, adverbs, phases),
/// as the validator and the player find it (`resources` is never null: the service's own
/// locator when none was given).
std::shared_ptr<const anim::GestureCatalog> characterOf(const ResourceLocator *resources,
                                                        formats::ResourceCache *cache,
                                                        const Names::Entity *e, const Document *doc)
{
    if (!e || e->type != u"human") return nullptr;
    const QString folder =
        resources->findCharacterOrDefault(e->resourcePath, doc ? doc->fileName : QString());
    if (folder.isEmpty()) return nullptr;
    formats::FormatErrors errors;
    return cache->catalog(folder, errors);
}

/// The phases of gesture `g` of `catalog` (its first sample's, which all samples share).
const std::vector<anim::Phase> &phasesOf(const anim::GestureCatalog &catalog, int g)
{
    static const std::vector<anim::Phase> none;
    const auto &samples = catalog.gestures[size_t(g)].samples;
    if (samples.empty() || samples.front().clip < 0 ||
        size_t(samples.front().clip) >= catalog.clips.size())
        return none;
    return catalog.clips[size_t(samples.front().clip)].phases;
}

QString adverbList(const anim::GestureDefinition &g)
{
    QStringList a;
    for (const anim::AdverbDimension &d : g.adverbs)
        a << QStringLiteral("%1 %2..%3").arg(QString::fromStdString(d.name)).arg(d.min).arg(d.max);
    return a.isEmpty() ? QString() : QStringLiteral("adverbs: ") + a.join(QStringLiteral(", "));
}

void commandCompletion(Completion &c, const QString &text, qsizetype begin, qsizetype offset,
                       const Names &names, const ResourceLocator *resources,
                       formats::ResourceCache *cache, const Document *doc)
{
    const QString body = text.mid(begin, offset - begin);
    static const QRegularExpression entityOnly(QStringLiteral("^\\s*([A-Za-z_][\\w-]*)?$"));
    static const QRegularExpression command(
        QStringLiteral("^\\s*([A-Za-z_][\\w-]*)\\s*\\.\\s*([A-Za-z_]\\w*)?$"));
    static const QRegularExpression call(
        QStringLiteral("^\\s*([A-Za-z_][\\w-]*)\\s*\\.\\s*([A-Za-z_]\\w*)\\s*\\("),
        QRegularExpression::DotMatchesEverythingOption);
    if (const auto m = entityOnly.match(body); m.hasMatch()) {
        c.begin = offset - m.capturedLength(1);
        c.prefix = m.captured(1);
        for (const Names::Entity &e : names.entities)
            if (Registry::builtin().entityType(e.type) &&
                !Registry::builtin().entityType(e.type)->commands.isEmpty())
                add(c, e.name, Kind::Entity, e.type + QStringLiteral(" entity"), e.name + u'.');
        add(c, QStringLiteral("scene"), Kind::Entity, QStringLiteral("the scene"),
            QStringLiteral("scene."));
        filter(c);
        return;
    }
    if (const auto m = command.match(body); m.hasMatch()) {
        c.begin = offset - m.capturedLength(2);
        c.prefix = m.captured(2);
        if (const lang::EntityTypeSpec *t = names.typeOf(m.capturedView(1)))
            for (const lang::CommandSpec &cmd : t->commands)
                add(c, cmd.name, Kind::Command,
                    cmd.signature() + QStringLiteral(" - ") + firstSentence(cmd.doc),
                    cmd.name + (cmd.args.empty() && cmd.options.isEmpty() ? QStringLiteral("()")
                                                                          : QStringLiteral("(")));
        filter(c);
        return;
    }
    const auto m = call.match(body);
    if (!m.hasMatch()) return;
    const QString entity = m.captured(1);
    const lang::EntityTypeSpec *t = names.typeOf(entity);
    const lang::CommandSpec *spec = t ? t->command(m.capturedView(2)) : nullptr;
    if (!spec) return;
    const QStringView args = QStringView(body).mid(m.capturedEnd(0));
    const qsizetype argsBegin = begin + m.capturedEnd(0);
    const ArgState s = argState(args);
    const Names::Entity *ent = names.entity(entity);
    auto gestures = [&] { return characterOf(resources, cache, ent, doc); };
    if (s.inString) {
        c.begin = argsBegin + s.stringBegin;
        c.prefix = args.mid(s.stringBegin).toString();
        const lang::ArgSpec *a = !s.name.isEmpty()             ? spec->option(s.name)
                                 : s.index < spec->args.size() ? &spec->args[s.index]
                                                               : nullptr;
        if (!a) return;
        if (a->type == lang::ArgType::GestureRef) {
            if (const auto ch = gestures())
                for (const anim::GestureDefinition &g : ch->gestures)
                    add(c, QString::fromStdString(g.name), Kind::Gesture,
                        QString::fromStdString(g.doc).section(u'.', 0, 0), {});
        } else if (a->type == lang::ArgType::StateRef) {
            for (const QString &st : statesOf(names, entity))
                add(c, st, Kind::State);
        } else if (a->type == lang::ArgType::TaskRef) {
            for (const QString &task : names.tasks)
                add(c, task, Kind::Name, QStringLiteral("task"));
        } else if (a->type == lang::ArgType::EntityRef) {
            for (const Names::Entity &e : names.entities)
                if (e.name != entity) add(c, e.name, Kind::Entity, e.type);
            add(c, QStringLiteral("camera"), Kind::Entity, QStringLiteral("the viewer"));
        }
        for (const QString &v : a->enumValues)
            add(c, v, Kind::Value);
        filter(c);
        return;
    }
    const QStringView segment = args.mid(s.segmentBegin);
    static const QRegularExpression word(QStringLiteral("^\\s*([A-Za-z_]\\w*)?$"));
    const auto w = word.match(segment);
    if (s.name.isEmpty() && w.hasMatch()) {
        c.begin = offset - w.capturedLength(1);
        c.prefix = w.captured(1);
        // A positional entity reference may be an identifier: yuki.gaze(ken).
        if (s.index < spec->args.size() && spec->args[s.index].type == lang::ArgType::EntityRef) {
            for (const Names::Entity &e : names.entities)
                if (e.name != entity) add(c, e.name, Kind::Entity, e.type);
            add(c, QStringLiteral("camera"), Kind::Entity, QStringLiteral("the viewer"));
        }
        for (const lang::ArgSpec &o : spec->options)
            if (!s.given.contains(o.name))
                add(c, o.name, Kind::Argument, firstSentence(o.doc), o.name + u'=');
        if (spec->adverbArgs && !s.firstString.isEmpty())
            if (const auto ch = gestures()) {
                const int g = ch->find(s.firstString.toStdString());
                if (g >= 0)
                    for (const anim::AdverbDimension &d : ch->gestures[size_t(g)].adverbs) {
                        const QString n = QString::fromStdString(d.name);
                        if (!s.given.contains(n))
                            add(c, n, Kind::Argument,
                                QStringLiteral("adverb, %1 to %2 (default %3)")
                                    .arg(d.min)
                                    .arg(d.max)
                                    .arg(d.defaultValue),
                                n + u'=');
                    }
            }
        filter(c);
        return;
    }
    if (!s.name.isEmpty()) { // a named argument's value
        static const QRegularExpression value(QStringLiteral("=\\s*([A-Za-z_]\\w*)?$"));
        const auto v = value.match(segment);
        if (!v.hasMatch()) return;
        c.begin = offset - v.capturedLength(1);
        c.prefix = v.captured(1);
        if (const lang::ArgSpec *o = spec->option(s.name)) {
            if (o->type == lang::ArgType::Bool) {
                add(c, QStringLiteral("true"), Kind::Value);
                add(c, QStringLiteral("false"), Kind::Value);
            }
            for (const QString &e : o->enumValues)
                add(c, e, Kind::Value, {}, u'"' + e + u'"');
        }
        filter(c);
    }
}

void triggerCompletion(Completion &c, const QString &text, qsizetype begin, qsizetype offset,
                       const Names &names)
{
    const QString body = text.mid(begin, offset - begin);
    static const QRegularExpression start(QStringLiteral("^\\s*([A-Za-z]*)$"));
    static const QRegularExpression first(
        QStringLiteral("^\\s*on(?:Event|Change)\\s*\\(\\s*([A-Za-z_][\\w-]*)?$"));
    static const QRegularExpression state(
        QStringLiteral("^\\s*on(?:Event|Change)\\s*\\(\\s*([A-Za-z_][\\w-]*)\\s*,\\s*\"([^\"]*)$"));
    if (const auto m = start.match(body); m.hasMatch()) {
        c.begin = offset - m.capturedLength(1);
        c.prefix = m.captured(1);
        add(c, QStringLiteral("onEvent"), Kind::Command,
            QStringLiteral(
                "onEvent(entity, \"state\", value): fires when the state takes the value"),
            QStringLiteral("onEvent("));
        add(c, QStringLiteral("onChange"), Kind::Command,
            QStringLiteral("onChange(entity, \"state\"): fires on every change of the state"),
            QStringLiteral("onChange("));
    } else if (const auto f = first.match(body); f.hasMatch()) {
        c.begin = offset - f.capturedLength(1);
        c.prefix = f.captured(1);
        for (const Names::Entity &e : names.entities)
            add(c, e.name, Kind::Entity, e.type);
    } else if (const auto s = state.match(body); s.hasMatch()) {
        c.begin = offset - s.capturedLength(2);
        c.prefix = s.captured(2);
        for (const QString &st : statesOf(names, s.capturedView(1)))
            add(c, st, Kind::State);
    }
    filter(c);
}

} // namespace

Completion LanguageService::complete(const QString &text, qsizetype offset,
                                     const std::shared_ptr<const Document> &doc) const
{
    offset = std::clamp<qsizetype>(offset, 0, text.size());
    const Context ctx = analyze(text, offset);
    const Names names(doc.get());
    const Registry &reg = Registry::builtin();
    Completion c;
    c.begin = ctx.begin;
    c.prefix = text.mid(ctx.begin, offset - ctx.begin);
    switch (ctx.where) {
    case Context::None:
    case Context::Comment:
        return {};
    case Context::TagName: {
        const lang::ElementSpec *parent = reg.element(ctx.parent);
        const QStringList children = parent                 ? parent->children
                                     : ctx.parent.isEmpty() ? QStringList{QStringLiteral("MPML3D")}
                                                            : QStringList{};
        for (const QString &name : children)
            if (const lang::ElementSpec *e = reg.element(name))
                add(c, name, Kind::Element, firstSentence(e->doc));
        break;
    }
    case Context::ClosingTag:
        if (!ctx.parent.isEmpty()) add(c, ctx.parent, Kind::Element, {}, ctx.parent + u'>');
        break;
    case Context::AttributeName:
        if (const lang::ElementSpec *e = reg.element(ctx.element))
            for (const lang::AttributeSpec &a : e->attributes)
                if (!ctx.present.contains(a.name))
                    add(c, a.name, Kind::Attribute,
                        (a.required ? QStringLiteral("required. ") : QString()) +
                            firstSentence(a.doc),
                        a.name + QStringLiteral("=\""));
        break;
    case Context::AttributeValue: {
        const lang::ElementSpec *e = reg.element(ctx.element);
        const lang::AttributeSpec *a = e ? e->attribute(ctx.attribute) : nullptr;
        if (!a) return {};
        QString value = c.prefix;
        if (a->type == lang::ValueType::EventRefList || a->type == lang::ValueType::TaskRefList) {
            // A list: complete the item after the last comma.
            const qsizetype comma = value.lastIndexOf(u',');
            qsizetype from = comma + 1;
            while (from < value.size() && value[from].isSpace())
                ++from;
            c.begin += from;
            c.prefix = value.mid(from);
        }
        // Inside brackets: the subactions of the named action (its words, its gesture's phases).
        static const QRegularExpression bracket(QStringLiteral("^([A-Za-z_][\\w-]*)\\[(\\w*)$"));
        if (const auto m = bracket.match(c.prefix);
            m.hasMatch() && a->type == lang::ValueType::EventRefList && doc) {
            c.begin += m.capturedStart(2);
            c.prefix = m.captured(2);
            for (const Element &x : doc->elements) {
                if (!x.command || x.attributeValue(QStringLiteral("name")) != m.capturedView(1))
                    continue;
                const script::Command &cmd = *x.command;
                const QString first =
                    cmd.args.empty() ? QString() : cmd.args.front().value.text.toString();
                const lang::EntityTypeSpec *type = names.typeOf(cmd.entity);
                const lang::CommandSpec *spec = type ? type->command(cmd.name) : nullptr;
                const lang::Subactions subactions =
                    spec ? spec->behaviour.subactions : lang::Subactions::None;
                if (subactions == lang::Subactions::Words) {
                    int k = 0;
                    for (const auto &[wb, we] : speech::utteranceWords(first)) {
                        const QString index = QString::number(++k);
                        add(c, index, Kind::Value,
                            QStringLiteral("word: ") + first.mid(wb, we - wb),
                            index + QStringLiteral("]."));
                    }
                } else if (subactions == lang::Subactions::Phases) {
                    if (const auto ch = characterOf(m_resources, m_cache, names.entity(cmd.entity),
                                                    doc.get())) {
                        const int g = ch->find(first.toStdString());
                        if (g >= 0)
                            for (const anim::Phase &ph : phasesOf(*ch, g))
                                add(c, QString::fromStdString(ph.name), Kind::Value,
                                    QStringLiteral("phase %1").arg(QString::fromStdString(ph.name)),
                                    QString::fromStdString(ph.name) + QStringLiteral("]."));
                    }
                }
            }
            filter(c);
            return c;
        }
        switch (a->type) {
        case lang::ValueType::Enum:
            for (const QString &v : a->enumValues)
                add(c, v, Kind::Value);
            break;
        case lang::ValueType::Bool:
            add(c, QStringLiteral("true"), Kind::Value);
            add(c, QStringLiteral("false"), Kind::Value);
            break;
        case lang::ValueType::EntityRef:
        case lang::ValueType::ManagerRef:
            for (const Names::Entity &x : names.entities)
                add(c, x.name, Kind::Entity, x.type);
            if (a->type == lang::ValueType::ManagerRef)
                add(c, QStringLiteral("scene"), Kind::Entity);
            break;
        case lang::ValueType::TaskRefList:
            for (const QString &t : names.tasks)
                add(c, t, Kind::Name, QStringLiteral("task"));
            break;
        case lang::ValueType::EventRefList:
            for (const QString &p : names.perceptions)
                add(c, p, Kind::Name, QStringLiteral("perception"));
            for (const QStringList *list : {&names.tasks, &names.actions})
                for (const QString &n : *list) {
                    add(c, n + QStringLiteral(".begin"), Kind::Name);
                    add(c, n + QStringLiteral(".end"), Kind::Name);
                }
            break;
        default:
            break;
        }
        if (ctx.element == u"Property" && ctx.attribute == u"name")
            if (const lang::EntityTypeSpec *t = reg.entityType(ctx.enclosingType))
                for (const lang::PropertySpec &p : t->properties)
                    add(c, p.name, Kind::Name, firstSentence(p.doc));
        if (ctx.element == u"AdverbBinding") {
            const Names::Entity *ent = names.entity(ctx.entityName);
            if (ctx.attribute == u"parameter" && ent)
                for (const QString &s : ent->states)
                    add(c, s, Kind::State);
            if (const auto ch = characterOf(m_resources, m_cache, ent, doc.get())) {
                if (ctx.attribute == u"gesture")
                    for (const anim::GestureDefinition &g : ch->gestures)
                        add(c, QString::fromStdString(g.name), Kind::Gesture, adverbList(g));
                if (ctx.attribute == u"adverb") {
                    for (const anim::GestureDefinition &g : ch->gestures)
                        for (const anim::AdverbDimension &d : g.adverbs)
                            add(c, QString::fromStdString(d.name), Kind::Argument,
                                QString::fromStdString(g.name));
                }
            }
        }
        break;
    }
    case Context::Text:
        if (ctx.element == u"Property" && attributeIn(ctx.parentTag, u"name") == u"voice") {
            // espeak-ng's voices: its languages, and with a `+` typed, that language's
            // variants.
            while (c.begin < offset && text[c.begin].isSpace())
                ++c.begin;
            c.prefix = text.mid(c.begin, offset - c.begin);
            const qsizetype plus = c.prefix.indexOf(u'+');
            if (plus < 0) {
                for (const QString &l : speech::voiceLanguages())
                    add(c, l, Kind::Name, QStringLiteral("espeak-ng voice"));
            } else {
                const QString language = c.prefix.left(plus);
                for (const char *v : {"m1", "m2", "m3", "m4", "m5", "m6", "m7", "f1", "f2", "f3",
                                      "f4", "f5", "croak", "klatt", "whisper"})
                    add(c, language + u'+' + QLatin1StringView(v), Kind::Name,
                        QStringLiteral("espeak-ng voice variant"));
            }
            break;
        }
        if (ctx.element == u"Action")
            commandCompletion(c, text, ctx.begin, offset, names, m_resources, m_cache, doc.get());
        else if (ctx.element == u"Perception")
            triggerCompletion(c, text, ctx.begin, offset, names);
        return c;
    }
    filter(c);
    return c;
}

QString LanguageService::docsAt(const QString &text, qsizetype offset,
                                const std::shared_ptr<const Document> &doc) const
{
    if (offset < 0 || offset > text.size()) return {};
    qsizetype b = offset, e = offset;
    while (b > 0 && isNameChar(text[b - 1]))
        --b;
    while (e < text.size() && isNameChar(text[e]))
        ++e;
    if (b == e) return {};
    const QString word = text.mid(b, e - b);
    const Context ctx = analyze(text, e);
    const Registry &reg = Registry::builtin();
    switch (ctx.where) {
    case Context::TagName:
    case Context::ClosingTag:
        if (const lang::ElementSpec *s = reg.element(word))
            return QStringLiteral("<%1>\n%2").arg(word, s->doc);
        return {};
    case Context::AttributeName:
        if (const lang::ElementSpec *s = reg.element(ctx.element))
            if (const lang::AttributeSpec *a = s->attribute(word))
                return QStringLiteral("%1 (%2%3%4)\n%5")
                    .arg(word, lang::valueTypeName(a->type),
                         a->required ? QStringLiteral(", required") : QString(),
                         a->defaultValue.isEmpty() ? QString()
                                                   : QStringLiteral(", default ") + a->defaultValue,
                         a->doc);
        return {};
    case Context::Text: {
        if (ctx.element != u"Action") return {};
        const Names names(doc.get());
        const QString before = text.mid(ctx.begin, b - ctx.begin);
        static const QRegularExpression entityDot(QStringLiteral("([A-Za-z_][\\w-]*)\\s*\\.\\s*$"));
        if (const auto m = entityDot.match(before); m.hasMatch()) {
            if (const lang::EntityTypeSpec *t = names.typeOf(m.capturedView(1)))
                if (const lang::CommandSpec *c = t->command(word)) {
                    QString out = c->signature() + u'\n' + c->doc;
                    for (const lang::ArgSpec &a : c->args + c->options)
                        out += QStringLiteral("\n  %1: %2").arg(a.name, a.doc);
                    return out;
                }
            return {};
        }
        if (const Names::Entity *x = names.entity(word)) {
            if (before.trimmed().isEmpty())
                return QStringLiteral("%1: a %2 entity").arg(word, x->type);
        }
        // A gesture name in a gesture command's string.
        static const QRegularExpression gestureCall(
            QStringLiteral("([A-Za-z_][\\w-]*)\\s*\\.\\s*(?:gesture|posture)\\s*\\(\\s*\"$"));
        if (const auto m = gestureCall.match(before); m.hasMatch())
            if (const auto ch =
                    characterOf(m_resources, m_cache, names.entity(m.capturedView(1)), doc.get())) {
                const int g = ch->find(word.toStdString());
                if (g >= 0) {
                    const anim::GestureDefinition &def = ch->gestures[size_t(g)];
                    return QStringLiteral("gesture %1 (%2)\n%3\n%4")
                        .arg(word, QString::fromUtf8(anim::motionTypeName(def.type)),
                             QString::fromStdString(def.doc), adverbList(def));
                }
            }
        return {};
    }
    default:
        return {};
    }
}

} // namespace mpml3d::editor
