#pragma once

// The preview of a gestures file's gesture on its character (issue 19, items 1 and 3): the
// gesture blended for the adverb-space pane's probe, as the engine blends it, without a
// script.

#include "anim/verb.h"
#include "viewport/playerscene.h"

#include <QElapsedTimer>
#include <QObject>
#include <QPointer>
#include <QTimer>

#include <memory>
#include <vector>

namespace mpml3d::formats {
class ResourceCache;
}
namespace mpml3d::studio {
class CatalogDocument;
}

namespace mpml3d::editor {

/// Plays one gesture of a catalog document on the character of its gestures file: the
/// character's skeleton and meshes as the file on disk loads them (the resource cache), the
/// gesture as the document reads now (its samples' positions and animation files, unsaved
/// edits included), built into a verb and blended as the engine does (anim::Verb,
/// anim::GestureState) for the probe's adverbs. scene() is the character in that pose, for
/// the viewport.
///
/// Looping, it plays the blended gesture from its start to its end and again, at the speed
/// of the wall clock; held, it shows the pose at time(). The probe, an edit of the gesture
/// or of an animation file, and the time change the pose at once (sceneChanged()). Nothing
/// plays until start(); stop() ends it.
class GesturePreview : public QObject
{
    Q_OBJECT

public:
    explicit GesturePreview(formats::ResourceCache *cache, QObject *parent = nullptr);
    ~GesturePreview() override;

    void setCatalog(studio::CatalogDocument *catalog);
    void setGesture(int gesture);
    int gesture() const { return m_gesture; }
    /// The adverbs to blend for, in their units (clamped and defaulted as the engine does).
    void setProbe(const std::vector<float> &probe);

    /// Shows the gesture (looping or held, as it was last); false with why in error() when
    /// it cannot be built (no gesture, its character or an animation file does not load).
    bool start();
    void stop();
    bool active() const { return m_active; }
    const QString &error() const { return m_error; }

    /// Loops (true) or holds the pose at time().
    void setLooping(bool on);
    bool looping() const { return m_looping; }
    /// Holds the pose at `seconds` on the blended gesture (clamped to its duration).
    void setTime(double seconds);
    double time() const { return m_time; }
    /// The blended gesture's duration at the probe, 0 when none is built.
    double duration() const;

    /// The character in the pose now; empty while not active.
    const viewport::PlayerScene &scene() const { return m_scene; }
    /// The pose now (one entry per joint of the character's skeleton).
    const anim::Pose &pose() const { return m_pose; }
    /// The gesture state the pose is of (its weights and blended keytimes); null when none.
    const anim::GestureState *state() const { return m_state.get(); }

Q_SIGNALS:
    void sceneChanged();
    void activeChanged(bool active);
    /// time() moved (a frame of the loop, or setTime()).
    void timeChanged(double seconds);

private:
    /// Builds the verb from the document's gesture; false with error().
    bool rebuild();
    void evaluate();
    void tick();

    formats::ResourceCache *m_cache;
    QPointer<studio::CatalogDocument> m_catalog;
    int m_gesture = -1;
    std::vector<float> m_probe;
    bool m_active = false, m_looping = true;
    double m_time = 0;
    QString m_error;
    std::shared_ptr<const formats::LoadedCharacter> m_character;
    std::shared_ptr<anim::GestureCatalog> m_built; ///< the gesture and its bound clips
    std::unique_ptr<anim::GestureState> m_state;
    anim::Pose m_pose;
    viewport::PlayerScene m_scene;
    QTimer m_timer; ///< a frame of the loop
    QElapsedTimer m_clock;
};

} // namespace mpml3d::editor
