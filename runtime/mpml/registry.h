#pragma once

#include <QList>
#include <QString>
#include <QStringList>
#include <QStringView>
#include <cstdint>
#include <cstring>

namespace mpml3d::script {
struct Command;
}

/// The one registry of the MPML3D dialect: element types with their attributes, entity
/// types with their commands, properties and built-in states. The parser, the
/// validator, the XSD generator and the language reference are driven by it; the
/// editor's completion, hover docs and the graph legend read it too.
namespace mpml3d::lang {

/// Whether two names are equal. Names in scripts are short and most lookups compare
/// names of the same length that differ at the end (agent1, agent2, ...): the ends are
/// compared inline before the rest.
inline bool sameName(QStringView a, QStringView b)
{
    const qsizetype n = a.size();
    if (n != b.size()) return false;
    if (n == 0) return true;
    if (a[n - 1] != b[n - 1] || a[0] != b[0]) return false;
    return std::memcmp(a.data(), b.data(), size_t(n) * sizeof(QChar)) == 0;
}

/// How an attribute value, a property value or a state is read.
enum class ValueType {
    String,       ///< any text
    Name,         ///< an identifier: a letter or '_' followed by letters, digits, '_' or '-'
    Integer,      ///< a decimal integer, optionally signed
    Number,       ///< a decimal floating point number
    Weight,       ///< a number >= 0
    Bool,         ///< true or false
    Vector3,      ///< three numbers separated by white space, e.g. "-0.6 0 1.2"
    Enum,         ///< one of AttributeSpec::enumValues
    EntityRef,    ///< the name of a declared entity
    ManagerRef,   ///< an entity name or "scene"
    TaskRefList,  ///< task names separated by commas
    EventRefList, ///< sync references or perception names separated by commas
    Condition,    ///< a condition expression over entity states
    StateValue,   ///< typed by a sibling "type" attribute (StateParameter value)
};

/// The type of an entity state (and of a StateParameter).
enum class StateType { Float, Int, Bool, String };

QString valueTypeName(ValueType t);
QString stateTypeName(StateType t);

struct AttributeSpec
{
    QString name;
    ValueType type = ValueType::String;
    bool required = false;
    QString defaultValue;
    QStringList enumValues;
    QString doc;
};

/// What an element holds besides child elements.
enum class Content {
    None,    ///< only child elements (white space between them is ignored)
    Text,    ///< plain text (a title, a property value)
    Command, ///< one command: entity.command(arguments)
    Trigger, ///< an optional onEvent(...) / onChange(...) trigger
};

/// The elements of the dialect, for code that tells them apart (cheaper than names).
enum class ElementKind {
    Unknown,
    MPML3D,
    Head,
    Title,
    Camera,
    Entities,
    Entity,
    Property,
    StateParameter,
    AdverbBinding,
    Body,
    Task,
    Perception,
    Action,
    Parallel,
    Sequential,
    Selected
};

struct ElementSpec
{
    QString name;
    QString doc;
    Content content = Content::None;
    QList<AttributeSpec> attributes;
    QStringList children;  ///< element names allowed as children, in any order and number
    bool activity = false; ///< a node of the plot that can be named and referenced
    QString example;
    ElementKind kind = ElementKind::Unknown; ///< set from the name by Registry::addElement
    /// `children` as a set of kinds, and whether it names elements outside ElementKind
    /// (set by Registry::addElement): a quick test for the validator.
    uint32_t childKinds = 0;
    bool unknownChildren = false;

    const AttributeSpec *attribute(QStringView name) const;
    bool allowsChild(const ElementSpec &child) const;
};

/// The type of a command argument.
enum class ArgType {
    String,    ///< a string literal
    Number,    ///< a number literal
    Bool,      ///< true or false
    Any,       ///< a string, number or boolean literal
    EntityRef, ///< an entity name, as identifier or string; "camera" means the viewer
    TaskRef,   ///< a task name, as identifier or string
    StateRef,  ///< a state of the commanded entity, as string
    GestureRef ///< a gesture of the entity's catalog, as string
};

QString argTypeName(ArgType t);

struct ArgSpec
{
    QString name;
    ArgType type = ArgType::Any;
    bool optional = false; ///< positional but may be left out, or a named option
    QString defaultValue;
    QString doc;
    QStringList enumValues; ///< for a String argument: the values it may take, if limited
};

class CommandChecks;
class ActionHost;

/// What a command's actions act on. Speech, gesture, gaze and text are channels of their
/// entity: actions that occupy one run one at a time, the next waiting for it (different
/// channels run in parallel). State and scene commands change something at once; wait
/// lets time pass.
enum class Channel { Speech, Gesture, Gaze, Text, State, Scene, Wait };

QString channelName(Channel c); ///< "speech", "gesture", ...

/// The subactions of a command's actions, which sync references index (`q[4].begin`).
enum class Subactions {
    None,
    Words, ///< the words of its first argument, numbered from 1
    Phases ///< the phases of the gesture its first argument names, by number or name
};

/// What a command does to the task its TaskRef argument names.
enum class TaskChange {
    None,
    Start, ///< the task enters its manager's queue once the action has ended
    Stop   ///< the task stops, running or waiting, once the action has ended
};

/// What a command does: the one place that says it, read by the validator, the player and
/// the language service. The hooks are plain functions over interfaces declared beside
/// the registry (behaviour.h), which the validator and the player implement. Nothing else
/// in the code base tells commands apart by name.
struct CommandBehaviour
{
    Channel channel = Channel::Wait;
    /// An action holds its channel while it runs; others on the channel wait for it.
    bool occupies = false;
    Subactions subactions = Subactions::None;
    /// Checks beyond each argument against its ArgSpec; null: none.
    void (*check)(CommandChecks &checks, const script::Command &command) = nullptr;
    /// What an action does when it begins; null: it ends at once.
    void (*start)(ActionHost &host, const script::Command &command) = nullptr;
    /// A gesture command whose gesture holds (a posture): the body keeps its last pose until
    /// the next gesture, and the entity's `gesture` state keeps its name after the action
    /// ends. Otherwise the gesture is performed once and the state is emptied at its end.
    bool holds = false;
    /// What it does to the task it names: ActionHost::changeTask() does it, and the
    /// validator's messages say "started" or "stopped" after it.
    TaskChange task = TaskChange::None;
};

struct CommandSpec
{
    QString name;
    QList<ArgSpec> args;    ///< positional arguments, in order
    QList<ArgSpec> options; ///< named arguments: name=value
    /// Whether further named numeric arguments are accepted (a gesture's adverbs).
    bool adverbArgs = false;
    /// True when the action can end in the same instant it begins (no time passes);
    /// used to find start-link cycles that would loop without time passing.
    bool instant = false;
    QString doc;
    QString example;
    CommandBehaviour behaviour;

    const ArgSpec *option(QStringView name) const;
    QString signature() const; ///< e.g. "speak(text)" or "gesture(name, adverb=value...)"
};

struct StateSpec
{
    QString name;
    StateType type = StateType::String;
    QString doc;
    bool writable = false; ///< setStateParameter may change it (most built-ins the player keeps)
};

struct PropertySpec
{
    QString name;
    ValueType type = ValueType::String;
    QString doc;
    QString example;
};

struct EntityTypeSpec
{
    QString name;
    QString doc;
    QList<CommandSpec> commands;
    QList<StateSpec> states;
    QList<PropertySpec> properties;
    bool declarable = true;    ///< false for "scene": it always exists and cannot be declared
    bool usesResource = false; ///< resourcePath names a character folder

    const CommandSpec *command(QStringView name) const;
    const StateSpec *state(QStringView name) const;
    const PropertySpec *property(QStringView name) const;
};

/// A section of prose for the language reference (sync references, conditions, ...).
struct Topic
{
    QString title;
    QString text; ///< Markdown
};

class Registry
{
public:
    /// The MPML3D dialect of this player.
    static const Registry &builtin();

    const ElementSpec *element(QStringView name) const;
    const EntityTypeSpec *entityType(QStringView name) const;

    const QList<ElementSpec> &elements() const { return m_elements; }
    const QList<EntityTypeSpec> &entityTypes() const { return m_entityTypes; }
    const QList<Topic> &topics() const { return m_topics; }

    /// Names of all elements, commands of all entity types, ...: for suggestions.
    QStringList elementNames() const;

    // Building (used by the built-in definition and by tests).
    void addElement(ElementSpec spec);
    void addEntityType(EntityTypeSpec spec) { m_entityTypes.append(std::move(spec)); }
    void addTopic(Topic topic) { m_topics.append(std::move(topic)); }

private:
    QList<ElementSpec> m_elements;
    QList<EntityTypeSpec> m_entityTypes;
    QList<Topic> m_topics;
};

} // namespace mpml3d::lang
