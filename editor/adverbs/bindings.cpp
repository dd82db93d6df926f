#include "editor/adverbs/bindings.h"

#include "anim/catalog.h"
#include "anim/channel.h"
#include "mpml/document.h"
#include "mpml/resources.h"
#include "player/playback.h"

#include <QFileInfo>
#include <QHash>

namespace mpml3d::editor {

namespace {

/// An entity's resourcePath as the player reads it: the attribute, or a Property of it.
QString resourcePathOf(const Document &doc, const Element &entity)
{
    QString path = entity.attributeValue(u"resourcePath");
    for (int c : entity.children)
        if (doc.element(c).is(lang::ElementKind::Property) &&
            doc.element(c).attributeValue(u"name") == u"resourcePath")
            path = doc.element(c).text.trimmed().toString();
    return path;
}

QString canonicalFolder(const QString &path)
{
    const QString canonical = QFileInfo(path).canonicalFilePath();
    return canonical.isEmpty() ? QFileInfo(path).absoluteFilePath() : canonical;
}

} // namespace

std::vector<GestureBinding> bindingsOf(const Document &document, const ResourceLocator &resources,
                                       const QString &catalogPath,
                                       const anim::GestureDefinition &gesture)
{
    std::vector<GestureBinding> out;
    if (catalogPath.isEmpty()) return out;
    const QString catalogFolder = canonicalFolder(QFileInfo(catalogPath).absolutePath());
    const QString name = QString::fromStdString(gesture.name);
    QHash<int, bool> entityUsesCatalog; // by Entity element
    for (int i : document.elementsNamed(u"AdverbBinding")) {
        const Element &binding = document.element(i);
        if (binding.parent < 0) continue;
        const Element &entity = document.element(binding.parent);
        if (!entity.is(lang::ElementKind::Entity) || entity.attributeValue(u"type") != u"human")
            continue;
        if (binding.attributeValue(u"gesture").compare(name, Qt::CaseInsensitive) != 0) continue;
        const QString adverb = binding.attributeValue(u"adverb");
        int d = -1;
        for (size_t k = 0; k < gesture.adverbs.size() && d < 0; ++k)
            if (adverb == QString::fromStdString(gesture.adverbs[k].name)) d = int(k);
        if (d < 0) continue;
        auto uses = entityUsesCatalog.find(binding.parent);
        if (uses == entityUsesCatalog.end()) {
            const QString folder = resources.findCharacterOrDefault(
                resourcePathOf(document, entity), document.fileName);
            uses = entityUsesCatalog.insert(
                binding.parent, !folder.isEmpty() && canonicalFolder(folder) == catalogFolder);
        }
        if (!*uses) continue;
        GestureBinding b;
        b.entity = entity.attributeValue(u"name");
        b.parameter = binding.attributeValue(u"parameter");
        b.adverb = adverb;
        b.adverbIndex = d;
        b.script = document.fileName;
        b.line = int(document.range(binding.startTag).start.line);
        out.push_back(std::move(b));
    }
    return out;
}

LiveAdverbs::LiveAdverbs(player::Playback *playback, QObject *parent)
    : QObject(parent), m_playback(playback)
{
    if (!playback) return;
    playback->addObserver(this);
    connect(playback, &player::Playback::stepped, this, &LiveAdverbs::read);
    connect(playback, &player::Playback::stopped, this, &LiveAdverbs::reset);
}

LiveAdverbs::~LiveAdverbs()
{
    if (m_playback) m_playback->removeObserver(this);
}

void LiveAdverbs::follow(const QString &entity, const QString &gesture)
{
    if (entity == m_entity && gesture.compare(m_gesture, Qt::CaseInsensitive) == 0) return;
    m_entity = entity;
    m_gesture = gesture;
    // The gesture performing now, if it is this one, is found again from the agent's body.
    const bool was = live();
    m_id = 0;
    m_playing.clear();
    m_values.clear();
    if (player::Player *p = m_playback ? m_playback->player() : nullptr) {
        const QStringList bodies = entity.isEmpty() ? p->bodies() : QStringList{entity};
        for (const QString &b : bodies) {
            const anim::GestureChannel *channel = p->body(b);
            const anim::GestureState *s =
                channel ? channel->gestureState(channel->current()) : nullptr;
            if (s &&
                QString::fromStdString(s->verb().name()).compare(gesture, Qt::CaseInsensitive) ==
                    0) {
                m_id = channel->current();
                m_playing = b;
                break;
            }
        }
    }
    read();
    if (was && !live()) Q_EMIT changed();
}

void LiveAdverbs::gesture(const player::GestureEvent &e)
{
    if (m_gesture.isEmpty() || e.gesture.compare(m_gesture, Qt::CaseInsensitive) != 0) return;
    if (!m_entity.isEmpty() && e.entity != m_entity) return;
    if (e.begin) {
        if (m_id != 0 && e.entity != m_playing) return; // another agent's is followed
        m_id = e.id;
        m_playing = e.entity;
    } else if (e.id == m_id && e.entity == m_playing) {
        m_id = 0; // the read after this step says it is over
    }
}

void LiveAdverbs::read()
{
    std::vector<float> values;
    player::Player *p = m_playback ? m_playback->player() : nullptr;
    const anim::GestureChannel *channel = p && m_id ? p->body(m_playing) : nullptr;
    const anim::GestureState *s = channel ? channel->gestureState(m_id) : nullptr;
    if (!s) m_id = 0;
    if (s) values = s->adverbs();
    if (values == m_values) return;
    m_values = std::move(values);
    if (!live()) m_playing.clear();
    Q_EMIT changed();
}

void LiveAdverbs::reset()
{
    m_id = 0;
    m_playing.clear();
    if (m_values.empty()) return;
    m_values.clear();
    Q_EMIT changed();
}

} // namespace mpml3d::editor
