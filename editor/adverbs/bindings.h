#pragma once

// The state parameters that drive a gesture's adverbs (thesis 4.4, <AdverbBinding>), and the
// adverb values a running presentation plays a gesture with, as the adverb-space pane shows
// them (issue 19, item 4).

#include "player/events.h"

#include <QObject>
#include <QPointer>
#include <QString>

#include <cstdint>
#include <memory>
#include <vector>

namespace mpml3d {
class Document;
class ResourceLocator;
namespace anim {
struct GestureDefinition;
}
namespace player {
class Playback;
}
} // namespace mpml3d

namespace mpml3d::editor {

/// One <AdverbBinding> of a script that drives an adverb of the gesture shown.
struct GestureBinding
{
    QString entity;    ///< the agent whose state parameter it is
    QString parameter; ///< the StateParameter
    QString adverb;    ///< the adverb as the catalog spells it
    int adverbIndex = -1;
    QString script; ///< the script's file (absolute), empty for an unsaved one
    int line = 0;   ///< the AdverbBinding's line (from 1)
    friend bool operator==(const GestureBinding &, const GestureBinding &) = default;
};

/// The AdverbBindings of the checked script `document` that drive `gesture` of the gestures
/// file at `catalogPath`: those of a human entity whose character (its resourcePath, found
/// by `resources` as the player finds it; the default character when it is not found) is
/// the folder of that gestures file, naming the gesture (ignoring case, as the player
/// does) and one of its adverbs. In document order.
std::vector<GestureBinding> bindingsOf(const Document &document, const ResourceLocator &resources,
                                       const QString &catalogPath,
                                       const anim::GestureDefinition &gesture);

/// Follows the adverbs a gesture plays with while a presentation runs: the engine's values
/// (anim::GestureState::adverbs(), what its weights are taken at) of the gesture of that
/// name performing on one agent, read after every step of the playback (and after a single
/// step), so that state changes of bound parameters, which the engine takes up as they
/// happen, show at once. The agent is the one named by follow(), or, when none is named,
/// the first that begins the gesture.
class LiveAdverbs : public QObject, public player::PlayerObserver
{
    Q_OBJECT

public:
    /// Watches `playback` (an observer of it from now on, removed again when destroyed).
    explicit LiveAdverbs(player::Playback *playback, QObject *parent = nullptr);
    ~LiveAdverbs() override;

    /// The gesture (by name, ignoring case) and the agent (empty: any) to follow.
    void follow(const QString &entity, const QString &gesture);
    const QString &gestureName() const { return m_gesture; }
    /// The agent followed now: the one named, or the one whose gesture was caught.
    QString entity() const { return m_playing.isEmpty() ? m_entity : m_playing; }
    /// Whether the gesture performs on the agent now (its adverbs are live).
    bool live() const { return m_id != 0; }
    /// The engine's adverb values of the gesture performing, in the adverbs' units and
    /// order; empty when it does not perform.
    const std::vector<float> &values() const { return m_values; }

    void gesture(const player::GestureEvent &e) override;

Q_SIGNALS:
    /// values() changed, or the gesture began or ended (live()).
    void changed();

private:
    void read();
    void reset();

    QPointer<player::Playback> m_playback;
    QString m_entity, m_gesture;
    QString m_playing; ///< the agent the gesture performs on
    std::uint64_t m_id = 0;
    std::vector<float> m_values;
};

} // namespace mpml3d::editor
