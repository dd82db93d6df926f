#pragma once

// Internal to the player: its activity, channel and manager records and the fixed
// timings, shared by player.cpp (scheduling) and playeractions.cpp (actions).

#include "player.h"

#include "mpml/behaviour.h"

#include "anim/face.h"
#include "anim/gaze.h"
#include "formats/characterloader.h"
#include "speech/synthesizer.h"

#include <condition_variable>
#include <mutex>
#include <optional>

namespace mpml3d::player::detail {

/// The fixed phases of a gesture until the animation engine provides them.
struct PhaseSpan
{
    const char16_t *name;
    double begin, end;
};
inline constexpr PhaseSpan kGesturePhases[] = {
    {u"preparation", 0.0, 0.3}, {u"stroke", 0.3, 0.6}, {u"retraction", 0.6, 1.2}};
inline constexpr double kGestureDuration = 1.2;
inline constexpr double kPostureDuration = 0.8;

/// The channels of an entity on which actions queue (four per entity).
enum class ChannelKind { None, Speech, Gesture, Gaze, Text };

/// The channel an action of the command occupies, as its spec says; None for one that
/// occupies none (state, scene, wait, and the stop commands that act on a channel).
inline ChannelKind channelOf(const lang::CommandSpec *spec)
{
    if (!spec || !spec->behaviour.occupies) return ChannelKind::None;
    switch (spec->behaviour.channel) {
    case lang::Channel::Speech:
        return ChannelKind::Speech;
    case lang::Channel::Gesture:
        return ChannelKind::Gesture;
    case lang::Channel::Gaze:
        return ChannelKind::Gaze;
    case lang::Channel::Text:
        return ChannelKind::Text;
    default:
        return ChannelKind::None;
    }
}

inline StateValue valueOf(const script::Value &v)
{
    return StateValue::fromLiteral(v);
}

} // namespace mpml3d::player::detail

namespace mpml3d::player {

struct Player::Activity
{
    int element = -1;
    lang::ElementKind kind = lang::ElementKind::Unknown;
    QString name;
    int parent = -1;
    std::vector<int> children;
    /// Its phase, and when it entered it (for the snapshot): assigned as a Phase, read
    /// as one.
    class TrackedPhase
    {
    public:
        TrackedPhase &operator=(Phase p)
        {
            if (p != m_phase) {
                m_phase = p;
                m_since = m_clock ? *m_clock : 0;
            }
            return *this;
        }
        operator Phase() const { return m_phase; }
        double since() const { return m_since; }
        /// The time the player is at (Player::m_time), read at each change.
        void follow(const double *clock) { m_clock = clock; }

    private:
        Phase m_phase = Phase::Idle;
        double m_since = 0;
        const double *m_clock = nullptr;
    };
    TrackedPhase phase;
    bool hasStartOn = false;

    // Task
    int priority = 0;
    int manager = -1;
    bool restart = false;
    int cursor = 0;         ///< the sequential child that runs (Task, Sequential)
    bool advancing = false; ///< Task, Sequential: startChildren() is starting a child
    bool again = false;     ///< ...and must look at the cursor again when that returns
    bool preempted = false; ///< waiting to resume
    bool started = false;   ///< has run before (for resume)
    bool starting = false;  ///< Parallel: starting its children (it cannot end meanwhile)

    // Selected child choice
    std::optional<plot::Condition> condition;
    double weight = 1;

    // Action
    const script::Command *command = nullptr;
    const lang::CommandSpec *spec = nullptr; ///< what the command does
    int task = -1;                           ///< startTask, stopTask: the task it names
    int channel = -1;
    double beganAt = 0;
    quint64 generation = 0; ///< invalidates timers of an earlier run
    speech::Utterance utterance;
    std::uint64_t gesture = 0; ///< its id on the entity's gesture channel (0: none)
    struct OpenSubaction
    {
        int index; ///< from 0
        bool word; ///< a word, else a phase
        QString label;
    };
    std::vector<OpenSubaction> open; ///< subactions begun and not yet ended
};

/// A character loading on a worker thread for a body: what the cache gave, handed over
/// once, complete, under the mutex.
struct Player::Reload
{
    std::mutex mutex;
    std::condition_variable done;
    bool ready = false; ///< `loaded` and `errors` are set
    std::shared_ptr<const formats::LoadedCharacter> loaded;
    formats::FormatErrors errors;

    bool isReady()
    {
        const std::lock_guard lock(mutex);
        return ready;
    }
    void wait()
    {
        std::unique_lock lock(mutex);
        done.wait(lock, [this] { return ready; });
    }
};

/// A human entity's body: its character and gesture channel.
struct Player::Body
{
    QString entity;
    std::shared_ptr<const formats::LoadedCharacter> loaded;
    QString folder;                 ///< where the character was loaded from
    quint64 generation = 0;         ///< the cache's generation when `loaded` was last looked up
    std::shared_ptr<Reload> reload; ///< a newer character loading in the background
    /// Characters replaced while gestures of theirs still played or were queued: their
    /// verbs point into them. Let go once the body rests.
    std::vector<std::shared_ptr<const formats::LoadedCharacter>> retired;
    std::unique_ptr<anim::GestureChannel> channel;
    anim::GazeController gaze;
    anim::Pose pose;                     ///< the channel's pose with the gaze on top: what is drawn
    std::vector<std::string> morphNames; ///< every morph target of the character's meshes
    std::vector<float> morphWeights;     ///< one per name, now
    std::vector<anim::VisemeKey> speech; ///< the mouth shapes of the utterance being spoken
    double speechStart = 0;
    int index = 0;                 ///< for the blink rhythm
    int expressionSlot = -1;       ///< its `expression` state
    std::vector<float> expression; ///< per morph target: the expression's weight now
    struct Gesture
    {
        int activity = -1;
        QString name;
        bool posture = false;
    };
    QHash<quint64, Gesture> gestures; ///< engine id -> what it performs (kept after it ends)
    struct Binding
    {
        int slot;
        std::uint64_t id;
        int dimension;
    };
    std::vector<Binding> bindings;
};

struct Player::Channel
{
    std::vector<int> queue; ///< actions waiting; the running one is `current`
    int current = -1;
};

struct Player::Manager
{
    QString name;
    int running = -1;
    std::vector<int> waiting; ///< by priority, then start order
};

} // namespace mpml3d::player
