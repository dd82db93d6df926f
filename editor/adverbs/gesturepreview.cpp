#include "editor/adverbs/gesturepreview.h"

#include "anim/character.h"
#include "documents/catalogdocument.h"
#include "formats/resourcecache.h"

#include <QFileInfo>

#include <algorithm>
#include <cmath>

namespace mpml3d::editor {

GesturePreview::GesturePreview(formats::ResourceCache *cache, QObject *parent)
    : QObject(parent), m_cache(cache)
{
    m_timer.setInterval(16); // about a frame at 60 Hz
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &GesturePreview::tick);
}

GesturePreview::~GesturePreview() = default;

void GesturePreview::setCatalog(studio::CatalogDocument *catalog)
{
    if (catalog == m_catalog) return;
    if (m_catalog) m_catalog->disconnect(this);
    m_catalog = catalog;
    m_gesture = -1;
    if (catalog) {
        // Any edit of the gesture or of an animation file: the verb is built again.
        auto changed = [this] {
            if (m_active && !rebuild()) stop();
        };
        connect(catalog, &studio::CatalogDocument::catalogChanged, this, changed);
        connect(catalog, &studio::CatalogDocument::animationTextChanged, this, changed);
    }
    if (m_active) stop();
}

void GesturePreview::setGesture(int gesture)
{
    if (gesture == m_gesture) return;
    m_gesture = gesture;
    m_time = 0;
    if (m_active && !rebuild()) stop();
}

void GesturePreview::setProbe(const std::vector<float> &probe)
{
    m_probe = probe;
    if (!m_state) return;
    m_state->setAdverbs(m_probe);
    evaluate();
}

bool GesturePreview::rebuild()
{
    m_state.reset();
    m_built.reset();
    m_error.clear();
    auto fail = [this](const QString &why) {
        m_error = why;
        return false;
    };
    if (!m_catalog || m_gesture < 0 || m_gesture >= int(m_catalog->catalog().gestures.size()))
        return fail(tr("No gesture is shown."));
    const QString file = m_catalog->fileName();
    if (file.isEmpty())
        return fail(tr("Save the gestures file first: its character is beside it."));
    formats::FormatErrors errors;
    std::shared_ptr<const formats::LoadedCharacter> character;
    if (m_cache) {
        character = m_cache->character(file, errors);
    } else if (auto read = std::make_shared<formats::LoadedCharacter>();
               formats::loadCharacter(file, *read, errors)) {
        character = std::move(read);
    }
    if (!character)
        return fail(tr("The character of %1 does not load: %2")
                        .arg(QFileInfo(file).fileName(),
                             errors.isEmpty() ? tr("unknown error") : errors.front().toString()));
    m_character = character;
    const anim::Skeleton &skeleton = character->character->skeleton();
    // The gesture as the document reads now, its samples' animations bound to the skeleton
    // as Character::build binds them.
    auto built = std::make_shared<anim::GestureCatalog>();
    anim::GestureDefinition def = m_catalog->catalog().gestures[size_t(m_gesture)];
    for (anim::GestureSample &s : def.samples) {
        const QString animation = QString::fromStdString(s.animation);
        const auto clip = m_catalog->clip(animation);
        if (!clip) {
            const formats::FormatError e = m_catalog->animationError(animation);
            return fail(e.message.isEmpty() ? tr("%1 is not read").arg(animation) : e.toString());
        }
        anim::Clip bound = *clip;
        if (const auto missing = bound.bind(skeleton); !missing.empty())
            return fail(tr("%1 animates the joint %2, which the model does not have")
                            .arg(animation, QString::fromStdString(missing.front())));
        s.clip = int(built->clips.size());
        built->clips.push_back(std::move(bound));
    }
    built->gestures.push_back(std::move(def));
    std::string why;
    auto verb = anim::Verb::build(*built, 0, &why);
    if (!verb) return fail(QString::fromStdString(why));
    m_built = std::move(built);
    m_state =
        std::make_unique<anim::GestureState>(std::move(verb), character->character->restPose());
    m_state->setAdverbs(m_probe);
    evaluate();
    return true;
}

bool GesturePreview::start()
{
    if (!rebuild()) {
        if (m_active) stop();
        return false;
    }
    const bool was = m_active;
    m_active = true;
    m_clock.restart();
    if (m_looping) m_timer.start();
    evaluate();
    if (!was) Q_EMIT activeChanged(true);
    return true;
}

void GesturePreview::stop()
{
    m_timer.stop();
    m_state.reset();
    m_built.reset();
    m_scene = {};
    if (!m_active) return;
    m_active = false;
    Q_EMIT activeChanged(false);
}

void GesturePreview::setLooping(bool on)
{
    m_looping = on;
    if (on && m_active) {
        m_clock.restart();
        m_timer.start();
    } else {
        m_timer.stop();
    }
}

void GesturePreview::setTime(double seconds)
{
    setLooping(false);
    m_time = std::clamp(seconds, 0.0, duration());
    evaluate();
    Q_EMIT timeChanged(m_time);
}

double GesturePreview::duration() const
{
    return m_state ? double(m_state->duration()) : 0.0;
}

void GesturePreview::tick()
{
    if (!m_state) return;
    const double elapsed = double(m_clock.restart()) / 1000.0;
    const double d = duration();
    m_time = d > 0 ? std::fmod(m_time + elapsed, d) : 0.0;
    evaluate();
    Q_EMIT timeChanged(m_time);
}

void GesturePreview::evaluate()
{
    if (!m_state || !m_character) return;
    m_time = std::clamp(m_time, 0.0, duration());
    m_state->seek(float(m_time));
    m_pose = m_character->character->restPose();
    m_state->evaluate(m_pose);
    if (!m_active) return;
    m_scene = viewport::PlayerScene::ofPose(m_character, m_pose,
                                            QString::fromStdString(m_state->verb().name()));
    Q_EMIT sceneChanged();
}

} // namespace mpml3d::editor
