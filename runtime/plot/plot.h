#pragma once

#include "mpml/document.h"

#include <memory>
#include <vector>

namespace mpml3d::detail {
class Checker;
}

/// The resolved plot of a checked document: what its names mean. The validator builds it
/// while it resolves the names (there is no other resolver): the player is built from it,
/// and go to definition, find references, the outline and the graph view read it.
namespace mpml3d::plot {

using script::Span;

/// What a name refers to.
enum class Target {
    Entity,     ///< index into Plot::entities()
    State,      ///< Plot::entities()[target].states[state]
    Activity,   ///< an activity id (its element)
    Perception, ///< a perception id (its element)
    Manager,    ///< index into Plot::managers()
};

/// Where a name is written, for the graph view and the editor's labels.
enum class Use {
    Definition,       ///< the name attribute of an Entity, StateParameter, activity or perception
    CommandEntity,    ///< `yuki` of `yuki.speak(...)`
    Argument,         ///< a command argument: `gaze(ken)`, `startTask("reply")`, a state name
    StartImmediately, ///< Body's startImmediately
    StartOn,          ///< an activity's startOn
    StopOn,           ///< an activity's stopOn
    Manager,          ///< a task's manager
    Trigger,          ///< a perception's onEvent / onChange
    Condition,        ///< a condition (of a perception or of a child of Selected)
    AdverbBinding,    ///< the parameter of an AdverbBinding
};

/// One use (or the definition) of a name: where it stands and what it resolves to.
struct Reference
{
    Span span; ///< the name, UTF-16 indices into the document's text (without quotes)
    Target target = Target::Entity;
    int index = -1;   ///< by `target`: entity, activity or perception id, manager
    int state = -1;   ///< Target::State: the state's index in its entity
    int element = -1; ///< the element it is written in
    Use use = Use::Definition;
    bool isDefinition() const { return use == Use::Definition; }
};

/// A state of an entity: built in by its type, or declared by a StateParameter.
struct State
{
    QStringView name;
    lang::StateType type = lang::StateType::String;
    int element = -1; ///< the StateParameter, -1 for a built-in state
    bool writable = false;
};

struct Entity
{
    QStringView name;
    const lang::EntityTypeSpec *type = nullptr; ///< null when its type is unknown
    int element = -1;                           ///< -1 for the implicit scene (entity 0)
    int manager = -1;                           ///< its task manager
    std::vector<State> states;                  ///< built-in first, then declared
    /// Its Property children: (name, value without surrounding white space).
    std::vector<std::pair<QStringView, QStringView>> properties;

    int stateIndex(QStringView state) const;     ///< -1 if it has no such state
    QStringView property(QStringView key) const; ///< the last Property of that name
};

/// A task manager (thesis 4.3): the scene's first, then one per entity.
struct Manager
{
    QStringView name;
    int entity = -1; ///< index into Plot::entities()
    std::vector<int>
        tasks; ///< the tasks it manages, by priority (highest first), then document order
};

/// What a preempted task does when it runs again.
enum class Resume { Continue, Restart };

/// Every activity of the body (Task, Action, Parallel, Sequential, Selected), perceptions
/// aside. The id is the element's index in the Document.
struct Activity
{
    int id = -1;
    lang::ElementKind kind = lang::ElementKind::Unknown;
    QStringView name; ///< empty when unnamed
    Span span;        ///< the element, start tag to end tag
    int parent = -1;  ///< the enclosing activity's id, -1 for a task
    std::vector<int> children;
    bool waitsForStart = false; ///< has a startOn attribute: it begins only when a link fires

    // Actions.
    const script::Command *command = nullptr;
    const lang::CommandSpec *spec = nullptr; ///< null when entity or command is unknown
    int entity = -1;                         ///< the entity the command acts on
    int task = -1;                           ///< startTask / stopTask: the task its argument names

    // Tasks.
    int priority = 0;
    int manager = -1;
    Resume resume = Resume::Continue;

    // Children of Selected.
    const script::ExprTree *condition = nullptr;
    double weight = 1;
};

/// A typed link of the plot.
struct Link
{
    enum class Kind { StartImmediately, StartOn, StopOn };
    enum class Point { Begin, End, Fires }; ///< Fires: a perception
    Kind kind = Kind::StartOn;
    int target = -1; ///< the activity started or stopped
    int source = -1; ///< the activity or perception whose event it listens to; the Body
                     ///< element for StartImmediately
    Point point = Point::Begin;
    /// A subaction (a word or a gesture phase), from 0; -1: the whole activity, or a phase
    /// named by `label` whose number the gesture catalog knows.
    int subaction = -1;
    QStringView label; ///< the index as written: "3", "stroke"; empty without one
    Span span;         ///< the reference
};

/// A reference to a task, activity or perception that makes no link: its name resolves to
/// nothing, or to the wrong kind of thing, or names a subaction that does not exist. The
/// validator reports each with an error where it records it; the graph draws it as a
/// broken edge that leads to the problem.
struct Unresolved
{
    Span span;        ///< the reference as written (for startOn: name, index and point)
    QStringView name; ///< the name as written
    int element = -1; ///< the element it is written in: the activity, the Body, the action
    /// StartOn, StopOn, StartImmediately, or Argument (a scene.startTask or stopTask
    /// argument: the action's command says which)
    Use use = Use::StartOn;
    /// The activity or perception the name does name (of the wrong kind, or without that
    /// subaction or event); -1 when it names nothing.
    int resolved = -1;
};

struct Perception
{
    int id = -1; ///< its element
    QStringView name;
    Span span;
    const script::Trigger *trigger = nullptr;    ///< null: fires when the condition turns true
    const script::ExprTree *condition = nullptr; ///< null: none
    /// The states its trigger and condition read: (entity, state) index pairs, the trigger's first.
    std::vector<std::pair<int, int>> reads;
};

/// An immutable resolved plot. Built for every parsed document, also one with errors:
/// what does not resolve (an unknown name, a link to a non-task) is simply absent, the
/// rest is there. Only a document without errors is fit to play. It keeps its document
/// alive; its names and spans point into it.
class Plot
{
public:
    /// The pieces, as the validator assembles them.
    struct Parts
    {
        std::vector<Entity> entities;
        std::vector<Manager> managers;
        std::vector<Activity> activities;
        std::vector<Perception> perceptions;
        std::vector<Link> links;
        std::vector<Reference> references;
        std::vector<Unresolved> unresolved;
        int body = -1;
    };
    Plot(std::shared_ptr<const Document> document, Parts parts);

    const std::shared_ptr<const Document> &document() const { return m_document; }

    /// The scene first, then the declared entities in document order.
    const std::vector<Entity> &entities() const { return m_parts.entities; }
    /// The scene's first, then one per declared entity (manager i belongs to entity i).
    const std::vector<Manager> &managers() const { return m_parts.managers; }
    /// In document order.
    const std::vector<Activity> &activities() const { return m_parts.activities; }
    /// The tasks' ids, in document order.
    const std::vector<int> &tasks() const { return m_tasks; }
    const std::vector<Perception> &perceptions() const { return m_parts.perceptions; }
    /// The startImmediately links first, as written (the order the plot starts them in);
    /// then by target in document order: its startOn links, then its stopOn links, each
    /// as written (the order the player follows them in).
    const std::vector<Link> &links() const { return m_parts.links; }
    /// Every resolved use and definition of a name, in document order.
    const std::vector<Reference> &references() const { return m_parts.references; }
    /// The references to tasks, activities and perceptions that make no link, in
    /// document order (each has an error among the check's diagnostics).
    const std::vector<Unresolved> &unresolved() const { return m_parts.unresolved; }
    /// The first Body element, -1 if there is none: its startImmediately starts the plot.
    int body() const { return m_parts.body; }

    /// By id (element index); null if that element is no activity of the plot.
    const Activity *activity(int id) const;
    const Perception *perception(int id) const;
    /// The activity or perception of that name, null if none.
    const Activity *activityNamed(QStringView name) const;
    const Perception *perceptionNamed(QStringView name) const;
    int entityIndex(QStringView name) const; ///< -1 if none
    /// The links that start or stop an activity, and those that listen to one.
    std::vector<const Link *> linksTo(int target) const;
    std::vector<const Link *> linksFrom(int source) const;

    /// The reference whose span holds a UTF-16 index (its end included), null if none.
    const Reference *referenceAt(qsizetype index) const;
    /// The definition a reference resolves to, null for one without (the scene, a
    /// built-in state).
    const Reference *definitionOf(const Reference &r) const;
    /// Whether two references name the same thing.
    static bool sameTarget(const Reference &a, const Reference &b);
    /// The name a reference resolves to, as a reader writes it: "yuki", "yuki.arousal",
    /// "intro".
    QString targetName(const Reference &r) const;

private:
    std::shared_ptr<const Document> m_document;
    Parts m_parts;
    std::vector<int> m_tasks;
};

} // namespace mpml3d::plot
