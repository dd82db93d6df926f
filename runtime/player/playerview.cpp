// What the viewport shows of the player: where entities stand, the scene's camera, and what
// each agent does now (its task, gesture, speech, text bubble and gaze).
#include "player_p.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace mpml3d::player {

using namespace detail;
using lang::ElementKind;

namespace {

std::optional<glm::vec3> vector3(const QString &text)
{
    const QStringList xyz = text.trimmed().split(u' ', Qt::SkipEmptyParts);
    if (xyz.size() != 3) return std::nullopt;
    bool ok[3] = {};
    const glm::vec3 v(xyz[0].toFloat(&ok[0]), xyz[1].toFloat(&ok[1]), xyz[2].toFloat(&ok[2]));
    return ok[0] && ok[1] && ok[2] ? std::optional(v) : std::nullopt;
}

} // namespace

void Player::readScene()
{
    for (int i : m_doc->elementsNamed(QStringLiteral("Entity"))) {
        const Element &e = m_doc->element(i);
        Placement placement;
        for (int c : e.children) {
            const Element &p = m_doc->element(c);
            if (!p.is(ElementKind::Property)) continue;
            const QString name = p.attributeValue(QStringLiteral("name"));
            const QString value = p.text.trimmed().toString();
            if (name == u"position") {
                if (const auto v = vector3(value)) placement.position = *v;
            } else if (name == u"rotation") {
                placement.heading = value.toFloat();
            } else if (name == u"scale") {
                bool ok = false;
                const float s = value.toFloat(&ok);
                if (ok && s > 0) placement.scale = s;
            }
        }
        m_placements.insert(e.attributeValue(QStringLiteral("name")), placement);
    }
    const std::vector<int> cameras = m_doc->elementsNamed(QStringLiteral("Camera"));
    if (!cameras.empty()) {
        const Element &c = m_doc->element(cameras.front());
        if (const auto eye = vector3(c.attributeValue(QStringLiteral("position")))) {
            m_camera.position = *eye;
            m_camera.fromScript = true;
        }
        if (const auto target = vector3(c.attributeValue(QStringLiteral("target"))))
            m_camera.target = *target;
        bool ok = false;
        const float fov = c.attributeValue(QStringLiteral("fov")).toFloat(&ok);
        if (ok) m_camera.fovY = std::clamp(fov, 10.0f, 120.0f);
    }
}

QStringList Player::objects() const
{
    QStringList names;
    for (int i : m_doc->elementsNamed(QStringLiteral("Entity")))
        if (m_doc->element(i).attributeValue(QStringLiteral("type")) == u"object")
            names << m_doc->element(i).attributeValue(QStringLiteral("name"));
    return names;
}

glm::mat4 Player::entityTransform(const QString &entity) const
{
    const Placement p = m_placements.value(entity);
    glm::mat4 m = glm::translate(glm::mat4(1.0f), p.position);
    m = glm::rotate(m, glm::radians(p.heading), glm::vec3(0, 1, 0));
    return glm::scale(m, glm::vec3(p.scale));
}

Player::AgentStatus Player::agentStatus(const QString &entity) const
{
    AgentStatus s;
    // The task of the action that began last among the entity's running actions.
    int latest = -1;
    for (size_t i = 0; i < m_activities.size(); ++i) {
        const Activity &a = m_activities[i];
        if (a.command && a.phase == Phase::Running && a.command->entity == entity &&
            (latest < 0 || a.beganAt >= m_activities[size_t(latest)].beganAt))
            latest = int(i);
    }
    for (int a = latest; a >= 0; a = m_activities[size_t(a)].parent)
        if (m_activities[size_t(a)].kind == ElementKind::Task) {
            s.task = m_activities[size_t(a)].name;
            break;
        }
    if (s.task.isEmpty() && m_managerOf.contains(entity)) {
        const Manager &m = m_managers[size_t(m_managerOf.value(entity))];
        if (m.running >= 0) s.task = m_activities[size_t(m.running)].name;
    }
    const int base = m_channelBase.value(entity, -1);
    auto current = [&](ChannelKind k) -> const Activity * {
        if (base < 0) return nullptr;
        const int a = m_channels[size_t(base + int(k) - 1)].current;
        return a >= 0 && m_activities[size_t(a)].phase == Phase::Running ? &m_activities[size_t(a)]
                                                                         : nullptr;
    };
    if (const Activity *speech = current(ChannelKind::Speech)) {
        s.speech = speech->utterance.text;
        const double t = m_time - speech->beganAt;
        for (const speech::WordTiming &w : speech->utterance.words)
            if (t >= w.begin && t < w.end) {
                s.wordBegin = w.textBegin;
                s.wordEnd = w.textEnd;
            }
    }
    if (const Activity *text = current(ChannelKind::Text)) {
        for (const script::Argument &arg : text->command->args)
            if (arg.name.isEmpty()) {
                s.written = arg.value.text.toString();
                break;
            }
    }
    const int b = m_bodyOf.value(entity, -1);
    if (b >= 0) {
        const Body &body = m_bodies[size_t(b)];
        if (const std::uint64_t id = body.channel->current())
            s.gesture = body.gestures.value(id).name;
        s.inTransition = body.channel->state() == anim::GestureChannel::State::Transition;
        s.gazePoint = body.gaze.target();
    } else if (const Activity *g = current(ChannelKind::Gesture)) {
        if (!g->command->args.empty()) s.gesture = g->command->args.front().value.text.toString();
    }
    const int slot = m_states->slot(entity, QStringLiteral("gazeTarget"));
    if (slot >= 0) s.gazeTarget = m_states->value(slot).text;
    return s;
}

} // namespace mpml3d::player
