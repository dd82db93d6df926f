#pragma once

#include "anim/catalog.h"

// Internal to the validator: the Checker and its helpers. Its work is split over
// validator.cpp (structure, values, entities, activities), checkreferences.cpp
// (references, commands, perceptions, conditions), startcycles.cpp (start-link cycles) and
// checkreach.cpp (what can never start or fire).

#include "parser.h"
#include "plot/plot.h"
#include "suggest.h"
#include "validator.h"

#include <QHash>
#include <QSet>
#include <QVarLengthArray>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>

namespace mpml3d::detail {

using lang::ArgType;
using lang::StateType;
using lang::ValueType;
using script::EventRef;
using script::Expr;
using script::Value;

/// A handful of named values (an entity's states, the entities): a linear search over a
/// few entries beats hashing.
template<typename V> class SmallMap
{
public:
    V *find(QStringView key)
    {
        for (auto &[k, v] : m_items)
            if (lang::sameName(k, key)) return &v;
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
        // FNV's low bits see only the characters' low bits; fold the high ones in, as
        // open addressing masks the low bits.
        h ^= h >> 29;
        h *= 0xbf58476d1ce4e5b9ull;
        h ^= h >> 32;
        return size_t(h);
    }
};

/// The activities by name: open addressing over one flat array of 24-byte slots, part of
/// the hash kept beside each key so that a probe rarely touches the text. Keys are views
/// into the document.
class NameIndex
{
public:
    struct Slot
    {
        const QChar *data = nullptr; ///< the name's characters (null: the slot is free)
        int size = 0;
        uint32_t hash = 0;
        int second = -1; ///< the element

        QStringView name() const { return {data, size}; }
    };

    /// Room for `n` names at a load of at most one half.
    void reserve(size_t n)
    {
        size_t capacity = 16;
        while (capacity < 2 * n)
            capacity *= 2;
        m_slots.assign(capacity, Slot{});
        m_size = 0;
    }
    const Slot *find(QStringView key) const { return find(key, NameHash{}(key)); }
    const Slot *find(QStringView key, uint64_t h) const
    {
        if (m_slots.empty()) return nullptr;
        const uint32_t tag = uint32_t(h >> 32);
        for (size_t i = h & (m_slots.size() - 1);; i = (i + 1) & (m_slots.size() - 1)) {
            const Slot &slot = m_slots[i];
            if (!slot.data) return nullptr;
            if (slot.hash == tag && lang::sameName(slot.name(), key)) return &slot;
        }
    }
    const Slot *end() const { return nullptr; }
    /// Asks the memory for the slot where a key of this hash would be looked up first.
    void prefetch(uint64_t h) const
    {
        if (!m_slots.empty()) __builtin_prefetch(&m_slots[h & (m_slots.size() - 1)]);
    }
    void emplace(QStringView key, int value) { emplace(key, value, NameHash{}(key)); }
    /// With the key's hash already computed (NameHash).
    void emplace(QStringView key, int value, uint64_t h)
    {
        if (2 * (m_size + 1) > m_slots.size()) grow();
        size_t i = h & (m_slots.size() - 1);
        while (m_slots[i].data)
            i = (i + 1) & (m_slots.size() - 1);
        // An empty key still needs a non-null pointer to mark the slot used.
        static const QChar empty{};
        m_slots[i] = {key.isEmpty() ? &empty : key.data(), int(key.size()), uint32_t(h >> 32),
                      value};
        ++m_size;
    }
    template<typename F> void forEach(F &&f) const
    {
        for (const Slot &slot : m_slots)
            if (slot.data) f(slot.name(), slot.second);
    }

private:
    void grow()
    {
        PooledVector<Slot> old = std::move(m_slots);
        reserve(std::max<size_t>(8, old.size()));
        for (const Slot &slot : old)
            if (slot.data) emplace(slot.name(), slot.second);
    }

    PooledVector<Slot> m_slots;
    size_t m_size = 0;
};

struct StateInfo
{
    StateType type = StateType::String;
    int element = -1;      ///< the StateParameter, or -1 for a built-in state
    bool writable = false; ///< a built-in state that scripts may set
    int index = -1;        ///< its place among its entity's states (the plot's state index)
};

struct EntityInfo
{
    QStringView name;
    const lang::EntityTypeSpec *type = nullptr;
    int element = -1; ///< -1 for the implicit scene
    int index = -1;   ///< its place among the entities (the plot's entity index)
    SmallMap<StateInfo> states;
    /// A human's gesture catalog (names, adverbs, phases; no mesh or keyframe), when its
    /// character's outline could be loaded.
    std::shared_ptr<const anim::GestureCatalog> catalog;
    QString characterName;

    /// The gesture named `gestureName` (ignoring ASCII case), or null.
    const anim::GestureDefinition *gesture(QStringView gestureName) const
    {
        if (!catalog) return nullptr;
        const int g = catalog->find(gestureName.toString().toStdString());
        return g < 0 ? nullptr : &catalog->gestures[size_t(g)];
    }
    /// The names of the catalog's gestures, in its order.
    QStringList gestureNames() const
    {
        QStringList names;
        if (catalog)
            for (const anim::GestureDefinition &g : catalog->gestures)
                names << QString::fromStdString(g.name);
        return names;
    }
};

/// The phases of a gesture of `catalog` (those of its first sample, which every sample
/// shares: GestureCatalog::validate), empty if it has none.
inline const std::vector<anim::Phase> &gesturePhases(const anim::GestureCatalog &catalog,
                                                     const anim::GestureDefinition &g)
{
    static const std::vector<anim::Phase> none;
    if (g.samples.empty() || g.samples.front().clip < 0 ||
        size_t(g.samples.front().clip) >= catalog.clips.size())
        return none;
    return catalog.clips[size_t(g.samples.front().clip)].phases;
}

inline bool parseNumber(QStringView s, double *out = nullptr)
{
    // The syntax of the schema's Number: optional sign, digits with an optional
    // fraction, an optional exponent; white space around it.
    const QStringView t = s.trimmed();
    QByteArray ascii;
    ascii.reserve(t.size());
    for (QChar c : t) {
        if (c.unicode() > 127) return false;
        ascii.append(char(c.unicode()));
    }
    const char *b = ascii.constData(), *e = b + ascii.size();
    if (b != e && *b == '+') ++b;
    double v = 0;
    const auto [end, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || end != e || b == e || !std::isfinite(v)) return false;
    if (out) *out = v;
    return true;
}

/// A whole number that fits an int (what the player reads it into).
inline bool parseInteger(QStringView s)
{
    const QStringView t = s.trimmed();
    qsizetype i = (!t.isEmpty() && (t[0] == u'+' || t[0] == u'-')) ? 1 : 0;
    if (i >= t.size() || t.size() - i > 10) return false;
    qint64 v = 0;
    for (qsizetype k = i; k < t.size(); ++k) {
        if (t[k] < u'0' || t[k] > u'9') return false;
        v = v * 10 + (t[k].unicode() - u'0');
    }
    return (t[0] == u'-' ? -v : v) >= std::numeric_limits<int>::min() &&
           (t[0] == u'-' ? -v : v) <= std::numeric_limits<int>::max();
}

/// Why `s`, which should be a number, is not one, when there is more to say than that:
/// " (write the digits 0-9)" for other scripts' digits, " (out of range)" for 1e999 or a
/// whole number too large for an int; otherwise empty.
inline QString numberHint(QStringView s)
{
    const QStringView t = s.trimmed();
    for (QChar c : t)
        if (c.unicode() > 127 && c.isDigit()) return QStringLiteral(" (write the digits 0-9)");
    QByteArray ascii = t.toLatin1();
    const char *b = ascii.constData(), *e = b + ascii.size();
    if (b != e && *b == '+') ++b;
    double v = 0;
    const auto [end, ec] = std::from_chars(b, e, v);
    if (end == e && b != e &&
        (ec == std::errc::result_out_of_range ||
         (ec == std::errc() && v == std::floor(v) && std::abs(v) > 2147483647.0)))
        return QStringLiteral(" (out of range)");
    return {};
}

inline bool parseBool(QStringView s)
{
    const QStringView t = s.trimmed();
    return t == u"true" || t == u"false" || t == u"1" || t == u"0";
}

inline bool parseVector3(QStringView s)
{
    const QStringList parts = s.toString().simplified().split(u' ', Qt::SkipEmptyParts);
    if (parts.size() != 3) return false;
    for (const QString &p : parts)
        if (!parseNumber(p)) return false;
    return true;
}

enum class Type { Unknown, Number, String, Bool };

inline QString typeWord(Type t)
{
    switch (t) {
    case Type::Number:
        return QStringLiteral("a number");
    case Type::String:
        return QStringLiteral("text");
    case Type::Bool:
        return QStringLiteral("true/false");
    default:
        return QStringLiteral("a value");
    }
}

inline Type stateValueType(StateType t)
{
    switch (t) {
    case StateType::Float:
    case StateType::Int:
        return Type::Number;
    case StateType::Bool:
        return Type::Bool;
    case StateType::String:
        return Type::String;
    }
    return Type::Unknown;
}

inline Type literalType(const Value &v)
{
    switch (v.kind) {
    case Value::Kind::Number:
        return Type::Number;
    case Value::Kind::String:
        return Type::String;
    case Value::Kind::Bool:
        return Type::Bool;
    default:
        return Type::Unknown;
    }
}

class Checker
{
public:
    Checker(const Document &doc, const lang::Registry &registry, const ValidatorOptions &options)
        : m_doc(doc), m_registry(registry), m_options(options), m_diags(options.maxDiagnostics)
    {
    }

    /// The diagnostics, sorted and held to ValidatorOptions::maxDiagnostics; `omitted`,
    /// when given, receives the counts of those left out.
    Diagnostics run(OmittedDiagnostics *omitted = nullptr);
    /// After run() with recording on: the plot, from what checking resolved.
    std::shared_ptr<const plot::Plot> plot(std::shared_ptr<const Document> document) const;
    /// Records what each name resolves to while checking, for plot().
    void recordPlot() { m_record.on = true; }

private:
    // ---- reporting ------------------------------------------------------------------

    Diagnostic &add(Severity severity, Span span, const QString &code, const QString &message);
    Diagnostic &error(Span span, const QString &code, const QString &message);
    void related(Diagnostic &d, Span span, const QString &message);
    void renameFix(Diagnostic &d, const QString &title, const QList<Span> &spans,
                   const QString &to);

    const Element &el(int i) const { return m_doc.element(i); }
    /// Asks the memory for what checking the elements after `i` (up to `to`) will read.
    void prefetch(size_t i, size_t to) const;
    static constexpr size_t kAhead = 4;

    /// The span of an element's text without surrounding white space.
    Span trimmedText(const Element &e) const;

    // ---- structure ------------------------------------------------------------------

    QStringList allowedParents(QStringView child) const;

    /// One walk over the elements in document order: where each one is (its parent, in
    /// the body, inside an unknown element); it collects the entities and the named
    /// activities on the way. Each element's own checks come after, in checkElements().
    void checkStructure();
    /// An element's place, attributes and values (checkElements() calls it).
    void checkElement(const Element &e);

    void checkAttributes(const Element &e);

    void invalidValue(const Attribute &a, const QString &message);

    void checkValue(const Element &e, const Attribute &a);

    /// A StateParameter value against its declared type.
    void checkTypedValue(Span span, QStringView type, QStringView v, const QString &what);

    // ---- entities ---------------------------------------------------------------------

    void collectEntity(int i);

    void checkEntityChildren(const Element &e, EntityInfo &info);
    /// The character of a human entity: where its resourcePath leads (and whether it may
    /// be loaded from there), and its catalog for the gesture checks.
    void checkCharacter(const Element &e, EntityInfo &info);
    /// Warns of a voice Property espeak-ng does not know.
    void checkVoice(const Element &property, QStringView voice);

    // ---- activities -------------------------------------------------------------------

    struct Named;
    void collectActivity(const Named &named, NameIndex &index);

    bool isInBody(int i) const { return m_flags[size_t(i)] & InBody; }

    QStringList activityNames(const std::function<bool(const Element &)> &filter = {}) const;

    QStringList entityNames() const;

    const EntityInfo *entity(QStringView name) const;

    // ---- references, commands, perceptions ---------------------------------------------

    /// Each of the elements [from, to) on its own: its place, attributes and values
    /// (checkElement), then its references, commands, perceptions and conditions.
    void checkElements(size_t from, size_t to);

    /// Names that must be tasks, for starting them (startImmediately, startTask) or
    /// stopping them (stopTask).
    void checkTaskNames(const QList<std::pair<QStringView, Span>> &names, bool stopping = false);

    /// Returns the activity or perception the reference names, or -1. `linkable`, when
    /// given, tells whether it is a link the player can follow (a perception, or an
    /// activity's begin or end, with a subaction that exists).
    int checkEventRef(const EventRef &r, bool *linkable = nullptr);
    /// The gesture of a gesture or posture command in its entity's catalog, or null (no
    /// catalog, or no such gesture: reported by checkArgument).
    const anim::GestureDefinition *gestureOf(const script::Command &c) const;
    void checkGestureArguments(const EntityInfo &target, const script::Command &c);

    void quoteFix(Diagnostic &d, const Value &v);

    /// Returns the command's spec when entity and command are known.
    const lang::CommandSpec *checkCommand(const Element &e, const script::Command &c);

    void checkArgument(const EntityInfo &target, const lang::CommandSpec &cmd,
                       const lang::ArgSpec &spec, const Value &v);

    void checkSetState(const EntityInfo &target, const script::Command &c,
                       const script::Argument &name, const script::Argument &value,
                       const script::Argument *seconds);

    const StateInfo *resolveState(QStringView entityName, Span entitySpan, QStringView state,
                                  Span stateSpan);

    void checkTrigger(const script::Trigger &t);

    Type checkExpr(const script::ExprTree &tree, int index);

    // ---- the plot (checkplot.cpp) ----------------------------------------------------------

    /// The span without the quotes around it, if the text there has them.
    Span unquoted(Span span) const;
    /// Records that the name at `span` resolves to `target` (a use of the kind m_use, in
    /// element m_element), when recording.
    void refer(Span span, plot::Target target, int index, int state = -1);
    void referAs(plot::Use use, int element, Span span, plot::Target target, int index,
                 int state = -1);
    /// Records a reference of element m_element (a use of the kind m_use) that makes no
    /// link, when recording; `resolved`: what its name names, if anything.
    void unlinked(Span span, QStringView name, int resolved);
    /// The link a startOn (or stopOn) reference of activity `target` makes to `source`.
    plot::Link plotLink(int target, bool startOn, const EventRef &r, int source) const;

    // ---- start-link cycles --------------------------------------------------------------

    bool isInstantLeaf(const lang::CommandSpec &spec, const script::Command &c) const;

    void checkCycles();

    // ---- what can never start or fire (checkreach.cpp) ------------------------------------

    /// Warns of tasks nothing starts, perceptions no link listens to, and startOn/stopOn
    /// references to activities that never run.
    void checkReach();

    const Document &m_doc;
    const lang::Registry &m_registry;
    const ValidatorOptions &m_options;
    DiagnosticCollector m_diags;
    SmallMap<EntityInfo> m_entities;
    /// Built by checkStructure() and only read after.
    std::shared_ptr<const NameIndex> m_activities = std::make_shared<NameIndex>();

    // Per element, compact (the elements themselves are large): what the later passes,
    // above all the cycle check, need without touching the elements again.
    enum Flag : uint8_t {
        InBody = 1,      ///< inside <Body>
        Activity = 2,    ///< a known element that is an activity
        StartOn = 4,     ///< has a startOn attribute
        InstantLeaf = 8, ///< an action whose command can end in the instant it begins
        Unchecked = 16,  ///< inside an unknown element: its content means nothing here
        Unknown = 32,    ///< an element this player does not know
        /// Has a startOn reference that makes no link (an error): it may start on what
        /// the author meant, so the reach check does not call it unreachable.
        UnlinkedStart = 64,
        /// Named by a startOn, stopOn, startImmediately or task argument, whether or not
        /// the reference makes a link (one that does not is an error).
        Referenced = 128,
    };
    PooledVector<uint8_t> m_flags;
    PooledVector<lang::ElementKind> m_kinds;
    PooledVector<int> m_parents;
    /// A named activity, for the index; the name and its hash are taken while the walk
    /// has the attribute at hand (filling the index then touches no attribute).
    struct Named
    {
        int element;
        const Attribute *name;
        QStringView value;
        uint64_t hash;
    };
    /// Start links found by checkElements: the element they start, the reference, and
    /// the activity or perception it names.
    struct StartLink
    {
        int element;
        const EventRef *ref;
        int source;
    };
    PooledVector<StartLink> m_startLinks;
    /// Every startOn/stopOn reference of an activity in the body that makes a link, for
    /// the reach check: the element it is written in, and the activity or perception it
    /// listens to.
    struct SyncLink
    {
        int element;
        int source;
        const EventRef *ref;
        bool startOn;
    };
    PooledVector<SyncLink> m_syncLinks;
    /// Tasks started by name: by the Body's startImmediately or a scene.startTask action
    /// (`element`), for the reach check.
    struct TaskStart
    {
        int element;
        int task;
    };
    PooledVector<TaskStart> m_taskStarts;
    /// Words per speech action, counted once however many references index them.
    PooledVector<int> m_wordCounts;
    /// What the checks resolved, for the plot: the element being checked and how the
    /// names it resolves now are used.
    struct PlotRecord
    {
        bool on = false;
        std::vector<plot::Reference> references;
        std::vector<plot::Link> links;
        std::vector<plot::Unresolved> unresolved;
        std::vector<std::pair<int, const lang::CommandSpec *>> commands; ///< action -> spec
        void clear()
        {
            references.clear();
            links.clear();
            unresolved.clear();
            commands.clear();
        }
        void append(const PlotRecord &other)
        {
            references.insert(references.end(), other.references.begin(), other.references.end());
            links.insert(links.end(), other.links.begin(), other.links.end());
            unresolved.insert(unresolved.end(), other.unresolved.begin(), other.unresolved.end());
            commands.insert(commands.end(), other.commands.begin(), other.commands.end());
        }
    };
    PlotRecord m_record;
    int m_element = -1;
    plot::Use m_use = plot::Use::Definition;
};

} // namespace mpml3d::detail
