#include "viewportwidget.h"

#include "viewport/selection.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

namespace mpml3d::viewport {

ViewportWidget::ViewportWidget(QWidget *parent)
    : QOpenGLWidget(parent), m_selection(new Selection(this))
{
    QSurfaceFormat format;
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setSamples(4);
    setFormat(format);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(200, 150);
    setMouseTracking(true); // hover names joints
    setSelection(m_selection);
}

ViewportWidget::~ViewportWidget()
{
    if (m_renderer) {
        makeCurrent();
        m_renderer->release();
        m_renderer.reset();
        doneCurrent();
    }
}

void ViewportWidget::setScene(PlayerScene scene)
{
    m_scene = std::move(scene);
    if (!m_framed) {
        m_camera.setHome(m_scene.initialCamera(float(width()) / float(std::max(1, height()))));
        m_framed = true;
    }
    update();
}

void ViewportWidget::frameAll()
{
    m_camera.focus(m_scene.min, m_scene.max, float(width()) / float(std::max(1, height())));
    update();
}

void ViewportWidget::frameSelected()
{
    const auto [min, max] = m_scene.boundsOf(m_selection->current().agent);
    m_camera.focus(min, max, float(width()) / float(std::max(1, height())));
    update();
}

void ViewportWidget::setOverlays(const OverlayOptions &options)
{
    m_overlays = options;
    if (!m_overlays.skeleton) m_hovered = {};
    update();
}

void ViewportWidget::setSkinning(SceneRenderer::Skinning s)
{
    m_skinning = s;
    update();
}

void ViewportWidget::setSelection(Selection *selection)
{
    if (m_selection && m_selection != selection) disconnect(m_selection, nullptr, this, nullptr);
    m_selection = selection;
    connect(m_selection, &Selection::changed, this, [this] { update(); });
    update();
}

void ViewportWidget::initializeGL()
{
    m_renderer = std::make_unique<SceneRenderer>();
    if (!m_renderer->initialize(&m_error)) m_renderer.reset();
}

void ViewportWidget::paintGL()
{
    if (!m_renderer) return;
    const qreal ratio = devicePixelRatioF();
    const Camera camera = m_camera.camera();
    m_renderer->setSkinning(m_skinning);
    m_renderer->render(m_scene.characters, camera,
                       QSize(int(width() * ratio), int(height() * ratio)), m_scene.props);
    QPainter painter(this);
    paintOverlays(painter, m_scene.agents, m_scene.objects, camera, size(), m_overlays,
                  m_selection->current(), m_hovered);
}

void ViewportWidget::mousePressEvent(QMouseEvent *e)
{
    m_last = m_pressed = e->position();
    m_dragged = false;
}

void ViewportWidget::mouseMoveEvent(QMouseEvent *e)
{
    const QPointF d = e->position() - m_last;
    m_last = e->position();
    if (e->buttons() == Qt::NoButton) {
        const JointRef over = m_overlays.skeleton ? pickJoint(m_scene.agents, m_camera.camera(),
                                                              size(), e->position())
                                                        .value_or(JointRef{})
                                                  : JointRef{};
        if (!(over == m_hovered)) {
            m_hovered = over;
            update();
        }
        return;
    }
    if ((e->position() - m_pressed).manhattanLength() > 3) m_dragged = true;
    if (e->buttons() & Qt::MiddleButton ||
        (e->buttons() & Qt::LeftButton && e->modifiers() & Qt::ShiftModifier))
        m_camera.pan(float(d.x()), float(d.y()), float(height()));
    else if (e->buttons() & Qt::LeftButton)
        m_camera.orbit(float(d.x()), float(d.y()), float(height()));
    update();
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent *e)
{
    if (e->button() != Qt::LeftButton || m_dragged) return;
    // A click: the joint under the cursor, or its agent while the skeleton is hidden.
    std::optional<JointRef> hit =
        pickJoint(m_scene.agents, m_camera.camera(), size(), e->position(), 14);
    if (hit && !m_overlays.skeleton) hit->joint.clear();
    m_selection->select(hit.value_or(JointRef{}));
}

void ViewportWidget::wheelEvent(QWheelEvent *e)
{
    m_camera.zoom(float(e->angleDelta().y()));
    update();
}

void ViewportWidget::keyPressEvent(QKeyEvent *e)
{
    switch (e->key()) {
    case Qt::Key_R:
        m_camera.reset();
        update();
        break;
    case Qt::Key_F:
        frameSelected();
        break;
    case Qt::Key_A:
    case Qt::Key_Home:
        frameAll();
        break;
    default:
        QOpenGLWidget::keyPressEvent(e);
    }
}

} // namespace mpml3d::viewport
