#pragma once

#include "anim/channel.h"
#include "entities/statestore.h"
#include "mpml/document.h"
#include "mpml/script.h"
#include "player/events.h"
#include "player/inputscript.h"
#include "player/trace.h"
#include "plot/perceptions.h"
#include "plot/plot.h"
#include "speech/synthesizer.h"

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace mpml3d {
class ResourceLocator;
namespace speech {
struct Utterance;
}
namespace formats {
struct LoadedCharacter;
struct FormatError;
class ResourceCache;
} // namespace formats
} // namespace mpml3d

namespace mpml3d::player {

/// The reactive plot of thesis 4.2-4.5 and 6.1, run in fixed steps: tasks scheduled by
/// their task managers (priorities, preemption, resume), containers, concrete actions on
/// the entities' channels, start and stop links (also on words and gesture phases),
/// perceptions and state parameters, fed by simulated user input. Every event goes to the
/// observers. The same document, input and seed give the same events.
///
/// Every human entity's gestures run on the animation engine (anim::GestureChannel) with
/// the character its resourcePath names (the default character when it cannot be found):
/// gesture actions queue on it, their phases are subactions (`g[stroke].begin`), adverbs
/// bound to state parameters follow them live. Engine events are reported at the end of
/// the step in which they happen. Without any character (no gesture catalog could be
/// loaded) gestures fall back to fixed timings: 1.2 s (phases preparation 0-0.3, stroke
/// 0.3-0.6, retraction 0.6-1.2), a posture 0.8 s. A gaze turn takes 0.4 s, a text bubble
/// 1.5 s plus 0.05 s per character.
class Player
{
public:
    struct Options
    {
        double step = 1.0 / 60.0; ///< seconds per step
        quint32 seed = 0;         ///< for Selected's weighted choices
        /// More events than this in one step are a runaway loop, however little time
        /// passes between them.
        int eventsPerStep = 10000;
        const ResourceLocator *resources =
            nullptr; ///< where characters are found; default dirs if null
        /// Where characters come from, shared with the validator and the views; null: the
        /// player loads its own. With a cache, a character whose files change while the
        /// player runs is taken up at the next step: gestures started from then on use the
        /// new catalog, those playing or queued finish with the one they started with, and
        /// links to gesture phases keep what they were resolved to when the player was
        /// built. A character whose skeleton changed, or that no longer loads, stays as it
        /// was until the player is built again (the latter with a diag event).
        formats::ResourceCache *cache = nullptr;
        /// With a cache: a changed character loads on a worker thread (QThreadPool) instead
        /// of inside step(), and the body takes it up at the first step boundary after the
        /// load is complete, never a half-loaded one; until then it plays on with the one
        /// it has. The step at which that happens depends on how long the load takes; given
        /// that step the run is deterministic (the same script, input, seed and swap step
        /// give the same trace). Off: the step that sees the change loads it (headless runs,
        /// where a step may take as long as it needs).
        bool reloadInBackground = false;
        anim::TransitionSettings transitions; ///< the engine's transition settings
        /// The texts the script speaks (a speak whose text is a string) are synthesized on a
        /// worker thread from the player's construction on (speech::prefetch), so that the
        /// step that starts speaking finds its utterance ready; synthesizing() says whether
        /// that is still going on. Off: each speech act synthesizes when it starts (headless
        /// runs, where the order of synthesis is that of the speech acts).
        bool synthesizeAhead = false;
    };

    /// Plays a plot of a document that passed validation without errors (CheckResult::plot).
    Player(std::shared_ptr<const plot::Plot> plot, Options options);
    /// Checks `document` for its plot first; it must pass validation without errors.
    Player(std::shared_ptr<const Document> document, Options options);
    ~Player();

    /// Whether a character is being loaded in the background for a body, or is loaded and
    /// waits for the next step (Options::reloadInBackground).
    bool reloading() const;
    /// Blocks until the characters loading in the background are loaded; the next step
    /// takes them up. The destructor waits for them too.
    void waitForReloads();

    /// Every event from now on goes to `observer` too (it outlives the player, or is
    /// removed first), after those added before it.
    void addObserver(PlayerObserver *observer) { m_observers.add(observer); }
    void removeObserver(PlayerObserver *observer) { m_observers.remove(observer); }
    const Options &options() const { return m_options; }
    void setInput(const InputScript &input);
    /// Simulated user input while it runs (the IDE's input panel and state inspector): as
    /// if the input file had this line. It takes effect at the next step, or at `e.time`
    /// if that is later; events at one time keep the order they were given in.
    void inject(InputEvent e);
    /// Fires a perception by name now, as if its trigger had happened (the IDE's fire
    /// buttons); false if there is no such perception.
    bool fire(const QString &perception);
    /// Fires a perception by name at the next step, as if its condition became true then
    /// (the graph's "Fire now"): an input event (InputEvent::perception) at the next step's
    /// time, so that an input file with that line would give the same run. False if there
    /// is no such perception.
    bool fireAtNextStep(const QString &perception);

    /// A call from outside the script that changes what the player does: inject(),
    /// fire(), fireAtNextStep() (as the inject it makes) or playGesture(), with the number
    /// of steps taken when it came. With the input and the options, what a fresh player
    /// needs to reach the same state (rerun()).
    struct OutsideInput
    {
        enum class Kind { Inject, Fire, Gesture };
        quint64 step = 0; ///< steps() when it came: it acts before step `step + 1`
        Kind kind = Kind::Inject;
        InputEvent input;             ///< Inject
        QString name;                 ///< Fire: the perception; Gesture: the entity
        anim::GestureRequest gesture; ///< Gesture
    };
    /// What came from outside since start(), in the order it came (replayed calls too).
    const std::vector<OutsideInput> &outsideInputs() const { return m_outside; }
    /// A fresh player, not started, of the same plot, options and input, which gives
    /// itself the inputs from outside that this one was given, and those this one still
    /// had to replay, each before the step it came before: started and stepped n times it
    /// is in the state this one was in after n steps (the runtime is deterministic), and
    /// it goes on as this one did. A new call from outside drops what it still has to
    /// replay (the run takes another course from there). Gesture channels changed
    /// directly (body()) are not replayed.
    std::unique_ptr<Player> rerun() const;
    /// The inputs from outside still to be replayed (rerun()), in order.
    const std::deque<OutsideInput> &pendingReplay() const { return m_replay; }
    /// The steps taken since start().
    quint64 steps() const { return m_steps; }

    /// Starts the presentation (Body startImmediately) at time 0.
    void start();
    /// Advances one step.
    void step();
    double time() const { return m_time; }
    /// Nothing runs, waits for time, or is left in the input.
    bool finished() const;
    /// Whether texts synthesized ahead (Options::synthesizeAhead) are not all ready yet: a
    /// step now might wait for espeak-ng.
    bool synthesizing() const;

    const StateStore &states() const { return *m_states; }

    /// The plot at one moment, read-only: what a graph view colours, what an inspector
    /// shows when it opens. Activities by id as the events name them (PlayerObserver).
    struct Snapshot
    {
        enum class Phase {
            Idle,    ///< not started, or stopped before it began
            Waiting, ///< its container reached it; it waits for its startOn event
            Queued,  ///< a task waiting for its manager, an action for its channel or body
            Running,
            Done, ///< ran to its end or was stopped
        };
        enum class ChannelKind { Speech, Gesture, Gaze, Text };
        struct Activity
        {
            int id = -1; ///< the index of its element in the Document
            lang::ElementKind kind = lang::ElementKind::Unknown;
            QString name;
            int parent = -1; ///< the container's id, -1 for a task
            Phase phase = Phase::Idle;
            double since = 0;       ///< when it entered `phase` (0 if it never left Idle)
            bool preempted = false; ///< a task interrupted, waiting to resume
            int channel = -1;       ///< an action's index in `channels`, -1 if it has none
        };
        /// One of an entity's four channels (speech, gesture, gaze, text).
        struct Channel
        {
            QString entity;
            ChannelKind kind = ChannelKind::Speech;
            std::vector<int> running; ///< the action that runs on it (one at most)
            std::vector<int> queued;  ///< the actions waiting for it, in the order they run
        };
        struct Manager
        {
            QString name;             ///< "scene" or the entity's
            int running = -1;         ///< the task that runs, -1 if none
            std::vector<int> waiting; ///< by priority, then start order
        };
        struct State
        {
            QString entity, state;
            StateValue value;
        };
        double time = 0;
        std::vector<Activity> activities; ///< in document order
        std::vector<Manager> managers;    ///< the scene's first, then one per entity
        std::vector<Channel> channels;
        std::vector<State> states; ///< by StateStore slot
        /// The activity with this id, nullptr if there is none.
        const Activity *activity(int id) const;
    };
    Snapshot snapshot() const;

    /// The human entities that have a body (a character on the animation engine).
    QStringList bodies() const;
    /// The object entities, in document order.
    QStringList objects() const;
    /// The gesture channel of a human entity, nullptr if it has none. Its pose is the
    /// entity's pose now.
    const anim::GestureChannel *body(const QString &entity) const;
    anim::GestureChannel *body(const QString &entity);
    /// Plays a gesture on an entity's body from outside the script (the IDE's Gesture
    /// Trigger), traced by name as the script's gestures are. Its engine id, 0 if the entity
    /// has no body or its catalog no such gesture.
    std::uint64_t playGesture(const QString &entity, const anim::GestureRequest &request);
    /// The pose a human's body has now: its gestures with the gaze on top. nullptr for an
    /// entity without a body.
    const anim::Pose *bodyPose(const QString &entity) const;
    /// The face of a human's body now: the morph targets with a weight above zero (mouth
    /// shapes from the phonemes it speaks, blinks).
    std::vector<std::pair<std::string, float>> bodyMorphs(const QString &entity) const;
    /// Where an entity stands (its `position` property, metres), the origin if it has none.
    glm::vec3 entityPosition(const QString &entity) const
    {
        return m_placements.value(entity).position;
    }
    /// The entity's placement as a matrix: its position, its heading (`rotation`, degrees
    /// about y) and its `scale`.
    glm::mat4 entityTransform(const QString &entity) const;

    /// The view of the scene: the script's `Camera` in the Head, or in front of the scene at
    /// eye height. `gaze(camera)` looks at its position: the user sits there.
    struct SceneCamera
    {
        glm::vec3 position{0.0f, 1.5f, 3.5f};
        glm::vec3 target{0.0f, 1.1f, 0.0f};
        float fovY = 30; ///< degrees
        bool fromScript = false;
    };
    const SceneCamera &camera() const { return m_camera; }

    /// What an agent does now, for the viewport's overlays.
    struct AgentStatus
    {
        QString task;    ///< the task its latest running action belongs to
        QString gesture; ///< the gesture performing, or the one a transition goes to
        bool inTransition = false;
        QString speech;                         ///< the text of the speech act running
        qsizetype wordBegin = -1, wordEnd = -1; ///< the word spoken now, in `speech`
        QString written;                        ///< the text bubble shown
        QString gazeTarget;                     ///< the entity (or `camera`) looked at
        std::optional<glm::vec3> gazePoint;     ///< where that is (world space)
    };
    AgentStatus agentStatus(const QString &entity) const;
    /// The character (model and engine data) of a human entity, nullptr if it has none.
    std::shared_ptr<const formats::LoadedCharacter> character(const QString &entity) const;

private:
    struct Activity;
    class Host; ///< what a command's start hook asks of the player (lang::ActionHost)
    struct Channel;
    struct Manager;
    struct Body;
    struct Reload;
    enum class Phase { Idle, Waiting, Queued, Running, Done };

    void build();
    /// A trace event at the current time (the build diagnostics kept for start()).
    TraceEvent event(const char *kind) const;
    /// What the events say of activity `activity` (an index into m_activities).
    ActivityRef ref(int activity) const;
    /// Hands `e` to every observer.
    template<class Event>
    void notify(void (PlayerObserver::*callback)(const Event &), const Event &e) const
    {
        m_observers.each(callback, e);
    }
    void notifyTask(TaskState state, int task, int by = -1);

    // The plot.
    void enqueueTask(int task);
    void runTask(int task, bool resumed);
    /// The manager's first waiting task runs, from the reaction queue, unless one runs.
    void handOver(int manager);
    void startActivity(int a);
    void startChildren(int a);
    void childEnded(int parent, int child);
    void endActivity(int a, bool stopped);
    void stopActivity(int a);
    /// Takes the actions under container `a` that wait on a channel off it, so that
    /// stopping the container does not let them begin.
    void withdrawQueued(int a);
    void startAction(int a);
    void beginAction(int a);
    void finishAction(int a, bool stopped);
    void fireEvent(int source, int point, int index, bool end); ///< point: 0 whole, 1 subaction
    /// Publishes a subaction's begin or end (index from 0; a word or a phase) and keeps
    /// track of the open ones, so that a stop ends them.
    void subaction(int a, bool end, int index, bool word, const QString &label);
    void firePerception(int perception);
    void schedule(double time, std::function<void()> fn);
    void setState(int slot, StateValue v, bool event = false);
    void applyInput(const InputEvent &e);
    void stateChanged(int slot, const StateValue &old);
    bool cascadeAllowed(int element);
    /// Link reactions run from a queue, not nested: a long cascade needs no deep stack.
    /// react() runs the queue at once unless it runs already.
    void react(std::function<void()> fn);
    /// Queues `fn` behind the reactions; it runs when the queue next runs, at the latest
    /// when the call from outside (start, step, fire) that led to it returns: never
    /// inside the call chain that queued it.
    void later(std::function<void()> fn);
    void drain();

    // Gestures on the animation engine (playergestures.cpp).
    void loadBodies();
    /// Takes up the characters the cache reloaded (Options::cache), at once or from the
    /// background (Options::reloadInBackground).
    void refreshBodies();
    /// The body plays `loaded` from now on, if it can (else a diag event says why not).
    void takeUp(Body &body, std::shared_ptr<const formats::LoadedCharacter> loaded,
                const QList<formats::FormatError> &errors);
    int phaseIndex(int sourceActivity, QStringView phase) const;
    int bodyOfActivity(int a) const;
    void startGesture(int a, int body);
    void beginGestureAction(int a); ///< Running, action.begin (the engine started it)
    void cancelGesture(int a);
    void stopGestures(int body);
    void updateBodies(double dt);
    void settle(int body);
    void bodyEvent(int body, const anim::ChannelEvent &e);
    void bindingsChanged(int slot);
    /// Points the entity's eyes and head at `target` (an entity name or "camera"); an empty
    /// target looks ahead again.
    void gazeAt(const QString &entity, const QString &target);
    /// Reads placements and the scene camera from the document.
    void readScene();
    /// How a speak command speaks: its rate, pitch and volume arguments over its entity's.
    speech::Prosody prosodyOf(const script::Command &c) const;
    /// The body's mouth follows the utterance's phonemes from now on (null: stops).
    void speakWith(const QString &entity, const speech::Utterance *utterance);

    std::shared_ptr<const plot::Plot> m_plot;
    std::shared_ptr<const Document> m_doc; ///< the plot's
    Options m_options;
    std::unique_ptr<StateStore> m_states;
    std::unique_ptr<plot::Perceptions> m_perceptions;
    ObserverList m_observers;
    std::vector<Activity> m_activities;
    std::vector<Manager> m_managers;
    std::vector<Channel> m_channels;
    std::vector<Body> m_bodies;
    QHash<QString, int> m_bodyOf; ///< entity name -> body
    struct Placement
    {
        glm::vec3 position{0.0f};
        float heading = 0, scale = 1;
    };
    QHash<QString, Placement> m_placements;
    SceneCamera m_camera;
    QHash<QString, int> m_channelBase; ///< entity -> its first channel (four per entity)
    QHash<int, int> m_ofElement;       ///< element (activity id) -> activity
    QHash<QString, int> m_managerOf;   ///< entity name -> manager
    QHash<QString, QString> m_voices;  ///< entity name -> espeak-ng voice
    /// Listeners of events: (source activity or perception element) -> links.
    struct Link
    {
        int target;     ///< activity
        bool stop;      ///< stopOn rather than startOn
        int point;      ///< 0 begin, 1 end, 2 fires (perception)
        int index = -1; ///< subaction (word or phase, 0-based), -1: the whole activity
    };
    std::multimap<int, Link> m_links; ///< keyed by source element
    struct Ramp
    {
        int slot;
        double from, to, begin, end;
        int action;
    };
    std::vector<Ramp> m_ramps;
    std::multimap<std::pair<double, quint64>, std::function<void()>> m_timers;
    quint64 m_sequence = 0;
    double m_time = 0;
    quint64 m_steps = 0;
    int m_cascade = 0;
    quint64 m_cascadeStep = ~quint64(0); ///< the step m_cascade counts events of
    bool m_runawayReported = false;
    std::deque<std::function<void()>> m_reactions;
    bool m_draining = false;
    std::mt19937 m_random;
    std::vector<TraceEvent> m_buildDiagnostics; ///< found while building, reported by start()
    std::vector<InputEvent> m_input;
    size_t m_nextInput = 0;
    std::vector<InputEvent> m_initialInput; ///< setInput()'s, for rerun()
    std::vector<OutsideInput> m_outside;
    std::deque<OutsideInput> m_replay;
    bool m_replaying = false; ///< a call comes from m_replay, not from outside
    /// A call from outside: noted; it drops the replay unless it is one.
    void noteOutside(OutsideInput input);
    /// The replayed calls due before the next step.
    void replayDue();
    /// The texts synthesized ahead (text, voice) that synthesizing() has not seen ready,
    /// the last checked first.
    struct Ahead
    {
        QString text, voice;
        speech::Prosody prosody;
    };
    mutable std::vector<Ahead> m_ahead;
    QHash<QString, speech::Prosody> m_prosody; ///< entity name -> its rate, pitch, volume
};

} // namespace mpml3d::player
