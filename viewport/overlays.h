#pragma once

#include "player/player.h"
#include "viewport/scenerenderer.h"

#include <QPointF>
#include <QSize>
#include <QString>

#include <optional>
#include <string>
#include <vector>

class QPainter;

namespace mpml3d::anim {
class Skeleton;
}

namespace mpml3d::viewport {

/// What the overlays show of one agent: where its joints are now (world space) and what
/// it does (Player::agentStatus).
struct AgentOverlay
{
    QString name;
    const anim::Skeleton *skeleton = nullptr; ///< owned by the character
    std::vector<glm::vec3> joints;            ///< world positions, one per skeleton joint
    glm::vec3 min{0.0f}, max{0.0f};           ///< bounds of its joints, widened by a head's size
    glm::vec3 top{0.0f};                      ///< just above its head: where labels go
    glm::vec3 eyes{0.0f};                     ///< between the eyes: where a gaze ray starts
    player::Player::AgentStatus status;
};

/// An object entity's name label, just above it.
struct ObjectOverlay
{
    QString name;
    glm::vec3 top{0.0f};
};

/// A joint of an agent, by name: the selection the viewport, the inspector and the curve
/// plots share.
struct JointRef
{
    QString agent;
    std::string joint; ///< empty: the agent as a whole
    bool operator==(const JointRef &) const = default;
    bool empty() const { return agent.isEmpty(); }
};

/// Which overlays are drawn; each can be switched on its own.
struct OverlayOptions
{
    bool skeleton = false; ///< bones and joints (joint names on hover)
    bool gazeRays = false; ///< a line from the eyes to what the agent looks at
    bool subtitles = true; ///< what is being said, the word spoken now highlighted
    bool bubbles = true;   ///< `write` text bubbles above the agents
    bool status = false;   ///< the current task and gesture above each agent, objects' names
};

/// Reads a list of overlays to switch on, as the command line gives it: names separated by
/// commas out of skeleton, gaze, subtitles, bubbles, tasks, or `all` or `none`. Those not
/// named are off. nullopt (with the reason in `error`) for an unknown name.
std::optional<OverlayOptions> parseOverlays(const QString &list, QString *error = nullptr);

/// Where world-space points land in a view of `size` pixels (the camera's matrices, once).
class Projection
{
public:
    Projection(const Camera &camera, QSize size);
    /// nullopt behind the camera.
    std::optional<QPointF> operator()(const glm::vec3 &p) const;

private:
    glm::mat4 m_viewProjection;
    QSize m_size;
};

/// Where a world-space point lands in a view of `size` pixels; nullopt behind the camera.
std::optional<QPointF> project(const Camera &camera, QSize size, const glm::vec3 &p);

/// Paints the overlays over a rendered frame of `size` pixels (the same camera and size the
/// frame was drawn with). `selected` is highlighted; `hovered` has its name shown.
void paintOverlays(QPainter &painter, const std::vector<AgentOverlay> &agents,
                   const std::vector<ObjectOverlay> &objects, const Camera &camera, QSize size,
                   const OverlayOptions &options, const JointRef &selected = {},
                   const JointRef &hovered = {});

/// The joint nearest to `at` within `radius` pixels (of any agent), if any.
std::optional<JointRef> pickJoint(const std::vector<AgentOverlay> &agents, const Camera &camera,
                                  QSize size, QPointF at, float radius = 10);

} // namespace mpml3d::viewport
