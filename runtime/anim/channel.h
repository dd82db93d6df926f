#pragma once

#include "character.h"
#include "transition.h"

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

namespace mpml3d::anim {

/// A request to perform a gesture on a channel.
struct GestureRequest
{
    int gesture = -1;           ///< Character::findGesture()
    std::vector<float> adverbs; ///< in the adverbs' units; missing values take the defaults
    bool interrupt = false;     ///< interrupt what plays now instead of queueing behind it
    bool repeat = false;        ///< perform the performing phase in cycles (see GestureChannel)
    bool hold = false;          ///< a posture: hold the end of the performing phase until
                                ///< something else is requested or the channel is stopped
    std::optional<TransitionVariant> variant; ///< the transition into this gesture
};

/// What happened on a channel during update(); `time` is the channel clock.
struct ChannelEvent
{
    enum Type {
        GestureBegan,     ///< id: the gesture starts (from rest, or its transition starts)
        PhaseBegan,       ///< id, phase
        PhaseEnded,       ///< id, phase
        GestureEnded,     ///< id, interrupted
        Repeated,         ///< id: a repeating gesture starts its next cycle
        TransitionBegan,  ///< id: the gesture transited from (when a transition to rest
                          ///< is cut, the gesture it left; 0: from rest), target: the
                          ///< gesture transited to (0: rest)
        TransitionEnded,  ///< target
        InterruptDeferred ///< id, phase: a vital phase makes the interruption wait
    };
    Type type;
    double time = 0;
    std::uint64_t id = 0;
    std::uint64_t target = 0;
    int phase = -1;
    bool interrupted = false;
    TransitionVariant variant = TransitionVariant::C1AL;
    float duration = 0; ///< TransitionBegan: d_max
};

/// The transition activity channel of thesis 6.2.5, with the secondary motion of 6.2.6.
///
/// Gestures are queued. A gesture started from rest plays from its beginning. At the end
/// of its performing phase, and of the vital phases that follow it (thesis 5.2.5: they are
/// always played), a gesture hands over to the next queued one by a transition into that
/// one's performing phase; with nothing queued it plays to its end and the channel rests
/// (a repeating gesture instead transits back into its own performing phase, cycle after
/// cycle, until something is queued or it is stopped; a holding posture stays at the end
/// of its performing phase). Once a gesture is past its performing phase and out of its
/// vital phases, anything queued takes over at once.
///
/// stop() and interrupting requests cut in at any moment: an immediate transition to the
/// next gesture or, if none, to the rest pose. A running transition can itself be cut by
/// a new one. A vital phase defers the cut until the next non-vital phase; a vital hold
/// phase of an interrupted gesture is skipped.
///
/// Events: a gesture begins when its transition begins (or at its first frame from rest)
/// and ends when a transition away from it begins (or at its last frame). The phases
/// before the performing phase are covered by the transition into it: they begin when it
/// begins and end when it ends (for the baselines, at once).
class GestureChannel
{
public:
    explicit GestureChannel(std::shared_ptr<const Character> character);

    const Character &character() const { return *m_character; }
    /// Gestures played from now on are the new character's (its catalog reloaded, say);
    /// those playing or queued keep the verbs they were requested with, and the rest pose
    /// and secondary motion are the new character's from the next update. Refused (false,
    /// nothing changes) unless the skeleton is the same: the same joints, names and parents.
    bool setCharacter(std::shared_ptr<const Character> character);
    void setSettings(const TransitionSettings &settings) { m_settings = settings; }
    const TransitionSettings &settings() const { return m_settings; }
    void setSecondaryEnabled(bool on) { m_secondaryOn = on; }
    bool secondaryEnabled() const { return m_secondaryOn; }

    /// Queues (or, with request.interrupt, cuts in with) a gesture. Returns its id, 0 when
    /// request.gesture is not a gesture of the character.
    std::uint64_t play(GestureRequest request);
    /// Interrupts what plays: transition to the next queued gesture or to rest.
    void stop();
    /// Removes a queued gesture, or stops it if it is the current one. False if unknown.
    bool cancel(std::uint64_t id);
    /// Changes the adverbs of a playing or queued gesture; when a transition runs towards
    /// it, its far junction moves with them. False if the id is unknown.
    bool setAdverbs(std::uint64_t id, std::span<const float> adverbs);
    bool setAdverb(std::uint64_t id, int dimension, float value);

    /// Advances the channel by dt seconds and appends what happened to `events`.
    void update(float dt, std::vector<ChannelEvent> *events = nullptr);

    /// The pose: primary motion plus secondary motion (if enabled).
    const Pose &pose() const { return m_pose; }
    /// The primary motion alone.
    const Pose &primaryPose() const { return m_primary; }
    double time() const { return m_time; }

    enum class State { Rest, Gesture, Transition };
    State state() const { return m_state; }
    /// The gesture playing, or the one a running transition goes to; 0 otherwise.
    std::uint64_t current() const { return m_current ? m_current->id : 0; }
    const GestureState *gestureState(std::uint64_t id) const;
    /// The running transition, nullptr unless state() is Transition.
    const Transition *transition() const
    {
        return m_state == State::Transition ? &m_transition : nullptr;
    }
    float transitionTime() const { return m_transitionTime; }
    std::vector<std::uint64_t> queued() const;
    /// Whether an interruption waits for a vital phase to end.
    bool interruptPending() const { return m_interrupt; }

private:
    struct Entry
    {
        std::uint64_t id = 0;
        GestureRequest request;
        GestureState state;
        bool retarget = false;  ///< adverbs changed while a transition goes to it
        std::vector<char> open; ///< phases begun and not yet ended
        int deferredBegin = -1; ///< keytime whose phases begin once the gesture moves on
    };

    void bindSecondary();
    void report(ChannelEvent::Type type, std::uint64_t id, int phase = -1);
    /// Ends the phases that end at `key` and, unless `begin` is false (the gesture hands
    /// over or holds there), begins those that begin there.
    void crossKey(Entry &e, int key, bool begin = true);
    void endPhases(Entry &e);
    void startFromRest();
    /// A transition from what runs now to `next` (at keytime `targetKey`, by default its
    /// performing phase's begin) or, without `next`, to rest.
    void transitTo(std::optional<Entry> next, bool interrupted, int targetKey = -1);
    int phaseAhead(const Entry &e) const;
    /// The keytime at which `e` hands over to a queued gesture: the end of its performing
    /// phase (or where it is now, if later) or, if vital phases follow there, the end of
    /// the last of them; at the latest its last keytime.
    int handOverKey(const Entry &e) const;
    std::optional<Entry> takeNext();
    Configuration currentConfiguration();
    float stepGesture(float dt);
    float stepTransition(float dt);
    void compose();

    std::shared_ptr<const Character> m_character;
    TransitionSettings m_settings;
    bool m_secondaryOn = true;
    State m_state = State::Rest;
    std::optional<Entry> m_current;
    std::deque<Entry> m_queue;
    std::optional<Entry> m_source; ///< LinearFade: the motion faded out keeps playing
    bool m_interrupt = false;
    bool m_deferredReported = false;
    Transition m_transition;
    float m_transitionTime = 0;
    std::uint64_t m_transitionFrom = 0; ///< the gesture the running transition left
    std::uint64_t m_nextId = 1;
    double m_time = 0;
    std::vector<ChannelEvent> *m_events = nullptr;
    Pose m_primary, m_pose, m_previous, m_scratch, m_target, m_sourcePose, m_secondaryPose;
    float m_previousDt = 0;
    bool m_targetIsStart =
        false; ///< the running transition goes to keytime 0, not the performing phase
    ClipCursor m_secondaryCursor;
    std::vector<int> m_secondaryJoints;
    std::vector<glm::quat> m_secondaryRestInverse; ///< per secondary joint
};

} // namespace mpml3d::anim
