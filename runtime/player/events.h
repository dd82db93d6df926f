#pragma once

// What a running presentation reports, typed: the callbacks of PlayerObserver and the
// events they carry. Activities and perceptions are named by their id, the index of their
// element in the checked Document (the plot model, the workspace's selection and the graph
// view use the same id). Every event that has a line in the JSON trace (trace.h) arrives
// in the order of those lines; a few (a task queued, a link firing, speech started) have
// no line and arrive where they happen among them.

#include "anim/transition.h"
#include "entities/statevalue.h"

#include <QString>
#include <QStringList>

#include <cstdint>
#include <functional>
#include <vector>

namespace mpml3d::speech {
struct Utterance;
}

namespace mpml3d::player {

/// An activity as events name it: its id and what the trace writes of it.
struct ActivityRef
{
    int id = -1;     ///< the index of its element in the Document
    QString name;    ///< its name attribute; may be empty (an action)
    QString entity;  ///< an action's entity; empty for a container or task
    QString command; ///< an action's command (speak, gesture, wait...); empty otherwise
    int line = 0;    ///< the line of its start tag (from 1)
};

/// What happened to a task under its task manager.
enum class TaskState {
    Queued,    ///< waits for its manager (a task of its priority or higher runs); no trace line
    Running,   ///< started (task.start)
    Preempted, ///< interrupted by a task of higher priority; it waits to resume (task.preempt)
    Resumed,   ///< runs again from the interrupted child (task.resume)
    Restarted, ///< runs again from its first child, resume="restart" (task.restart)
    Ended,     ///< ran to its end (task.end)
    Stopped,   ///< stopped by a link or a stopTask (task.stop)
};

struct TaskEvent
{
    double time = 0;
    TaskState state = TaskState::Running;
    int task = -1; ///< activity id
    QString name;
    QString manager; ///< the task manager's name: "scene" or the entity's
    int priority = 0;
    int by = -1;    ///< Preempted: the task that preempts it (activity id)
    QString byName; ///< ...and its name
};

enum class ActionState {
    Began,   ///< the action started on its channel (action.begin)
    Ended,   ///< it ran to its end (action.end)
    Stopped, ///< it was stopped: by a link, its task's preemption, an interruption
};

struct ActionEvent
{
    double time = 0;
    ActionState state = ActionState::Began;
    ActivityRef action;
};

/// A word of a speech act or a phase of a gesture beginning or ending.
struct SubactionEvent
{
    double time = 0;
    ActivityRef action;
    bool begin = true;
    int index = 0;        ///< from 0 (the trace writes it from 1)
    bool word = false;    ///< a word, else a gesture phase
    QString label;        ///< the word, or the phase's name
    bool stopped = false; ///< end: cut off by the action's stop (its end links do not fire)
};

/// A start or stop link reacting to the event it listens to.
struct LinkEvent
{
    enum class Point {
        Begin, ///< the source began (or its subaction `index` did)
        End,   ///< the source ended (or its subaction `index` did)
        Fires, ///< the source is a perception that fired
    };
    double time = 0;
    int from = -1;     ///< the source: an activity id, or a perception's element for Fires
    int to = -1;       ///< the activity started or stopped (activity id)
    bool stop = false; ///< stopOn, else startOn
    Point point = Point::Begin;
    int index = -1; ///< the subaction (word or phase) from 0; -1: the whole activity
};

struct PerceptionEvent
{
    double time = 0;
    int perception = -1; ///< its element in the Document
    QString name;
};

struct StateChangeEvent
{
    double time = 0;
    int slot = -1; ///< in the player's StateStore (Player::states())
    QString entity;
    QString state;
    StateValue old;
    StateValue value; ///< the new value
};

/// A speech act starts speaking: what it says, with its timing. The utterance lives as long
/// as the call; an audio player copies what it plays.
struct SpeechEvent
{
    double time = 0;
    ActivityRef action;
    const speech::Utterance *utterance = nullptr; ///< audio (if synthesized), words, phonemes
};

/// A speech act reaches a word (speech.word); its subaction begins right after.
struct WordEvent
{
    double time = 0;
    int action = -1; ///< activity id
    QString entity;
    int index = 0; ///< from 0 (the trace writes it from 1)
    QString word;  ///< without the punctuation around it
};

/// A gesture begins or ends on a body (the animation engine), or on the fixed timings of an
/// entity without one.
struct GestureEvent
{
    double time = 0;
    bool begin = true;
    QString entity;
    QString gesture; ///< as the catalog spells it
    int action = -1; ///< the gesture or posture action (activity id); -1 from outside the script
    std::uint64_t id = 0; ///< its id on the entity's anim::GestureChannel; 0 without a body
    /// begin: the adverbs it plays with, in the trace's order (on the fixed timings, the
    /// command's numeric named arguments, then the bound adverbs).
    struct Adverb
    {
        QString name;
        double value = 0;
        QStringList boundTo; ///< the state parameters it follows live
    };
    std::vector<Adverb> adverbs;
    bool interrupted = false; ///< end: cut off rather than played out
};

/// A transition on a body starts (gesture.transition): from a gesture (or rest) to the next.
struct TransitionEvent
{
    double time = 0;
    QString entity;
    QString from, to;                   ///< gesture names, "rest" for the rest pose
    std::uint64_t fromId = 0, toId = 0; ///< on the channel, 0 for rest
    anim::TransitionVariant variant = anim::TransitionVariant::C1AL;
    double duration = 0; ///< seconds (d_max)
    /// The engine's transition, to sample (Transition::evaluate, its curves) while the call
    /// lasts; copy it to keep it. Null when it had already been cut within the same step.
    const anim::Transition *transition = nullptr;
    double elapsed = 0; ///< how far `transition` has run at `time` (seconds)
};

/// An interruption waits for a vital phase to end (gesture.deferred).
struct DeferredEvent
{
    double time = 0;
    QString entity;
    QString gesture;
    QString phase; ///< the vital phase it waits for
    int action = -1;
};

struct DiagnosticEvent
{
    enum class Kind {
        Runaway, ///< too many events in one step; the rest of the step is dropped
        Speech,  ///< speech synthesis failed (the words carry estimated timings)
        Gesture, ///< a body has no such gesture
        Build,   ///< found while building the player (a character that cannot be loaded)
    };
    double time = 0;
    Kind kind = Kind::Runaway;
    QString message;
    int line = 0;      ///< the script line it concerns (from 1), 0 if none
    int activity = -1; ///< the activity (or perception) it concerns, -1 if none
};

/// Watches a player without the player knowing what it is: the JSON trace, the IDE's event
/// log and state inspector, later the graph view, the curve plots and the audio player.
/// Every callback does nothing unless overridden. Callbacks come on the thread that steps
/// the player, within Player::start(), step(), fire() and the like; an observer must not
/// call back into the player from them (read Player::snapshot() after the call instead).
class PlayerObserver
{
public:
    virtual ~PlayerObserver() = default;
    virtual void taskChanged(const TaskEvent &) {}
    virtual void actionChanged(const ActionEvent &) {}
    virtual void subaction(const SubactionEvent &) {}
    virtual void linkFired(const LinkEvent &) {}
    virtual void perceptionFired(const PerceptionEvent &) {}
    virtual void stateChanged(const StateChangeEvent &) {}
    virtual void speechStarted(const SpeechEvent &) {}
    virtual void speechWord(const WordEvent &) {}
    virtual void gesture(const GestureEvent &) {}
    virtual void transition(const TransitionEvent &) {}
    virtual void deferred(const DeferredEvent &) {}
    virtual void diagnostic(const DiagnosticEvent &) {}
};

/// Hands every event on to a list of observers, in the order they were added (what
/// Playback keeps across runs).
class ObserverList : public PlayerObserver
{
public:
    void add(PlayerObserver *o) { m_observers.push_back(o); }
    void remove(PlayerObserver *o) { std::erase(m_observers, o); }
    bool empty() const { return m_observers.empty(); }

    void taskChanged(const TaskEvent &e) override { each(&PlayerObserver::taskChanged, e); }
    void actionChanged(const ActionEvent &e) override { each(&PlayerObserver::actionChanged, e); }
    void subaction(const SubactionEvent &e) override { each(&PlayerObserver::subaction, e); }
    void linkFired(const LinkEvent &e) override { each(&PlayerObserver::linkFired, e); }
    void perceptionFired(const PerceptionEvent &e) override
    {
        each(&PlayerObserver::perceptionFired, e);
    }
    void stateChanged(const StateChangeEvent &e) override
    {
        each(&PlayerObserver::stateChanged, e);
    }
    void speechStarted(const SpeechEvent &e) override { each(&PlayerObserver::speechStarted, e); }
    void speechWord(const WordEvent &e) override { each(&PlayerObserver::speechWord, e); }
    void gesture(const GestureEvent &e) override { each(&PlayerObserver::gesture, e); }
    void transition(const TransitionEvent &e) override { each(&PlayerObserver::transition, e); }
    void deferred(const DeferredEvent &e) override { each(&PlayerObserver::deferred, e); }
    void diagnostic(const DiagnosticEvent &e) override { each(&PlayerObserver::diagnostic, e); }

    /// Calls `callback` with `e` on every observer in turn.
    template<class Event>
    void each(void (PlayerObserver::*callback)(const Event &), const Event &e) const
    {
        for (PlayerObserver *o : m_observers)
            (o->*callback)(e);
    }

private:
    std::vector<PlayerObserver *> m_observers;
};

/// An observer that calls a function for each diagnostic (the IDE marks the script's lines).
class DiagnosticObserver : public PlayerObserver
{
public:
    explicit DiagnosticObserver(std::function<void(const DiagnosticEvent &)> fn)
        : m_fn(std::move(fn))
    {
    }
    void diagnostic(const DiagnosticEvent &e) override { m_fn(e); }

private:
    std::function<void(const DiagnosticEvent &)> m_fn;
};

} // namespace mpml3d::player
