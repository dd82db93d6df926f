#include "viewportwidget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>

namespace mpml3d::viewport {

ViewportWidget::ViewportWidget(QWidget *parent) : QOpenGLWidget(parent)
{
    QSurfaceFormat format;
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setSamples(4);
    setFormat(format);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(200, 150);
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

void ViewportWidget::setScene(std::vector<CharacterDraw> characters, const glm::vec3 &min,
                              const glm::vec3 &max)
{
    m_characters = std::move(characters);
    m_min = min;
    m_max = max;
    if (!m_framed) frameAll();
    update();
}

void ViewportWidget::frameAll()
{
    m_camera.frame(m_min, m_max, float(width()) / float(std::max(1, height())));
    m_framed = true;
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
    m_renderer->render(m_characters, m_camera.camera(),
                       QSize(int(width() * ratio), int(height() * ratio)));
}

void ViewportWidget::mousePressEvent(QMouseEvent *e)
{
    m_last = e->position();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent *e)
{
    const QPointF d = e->position() - m_last;
    m_last = e->position();
    if (e->buttons() & Qt::MiddleButton ||
        (e->buttons() & Qt::LeftButton && e->modifiers() & Qt::ShiftModifier))
        m_camera.pan(float(d.x()), float(d.y()), float(height()));
    else if (e->buttons() & Qt::LeftButton)
        m_camera.orbit(float(d.x()), float(d.y()), float(height()));
    update();
}

void ViewportWidget::wheelEvent(QWheelEvent *e)
{
    m_camera.zoom(float(e->angleDelta().y()));
    update();
}

void ViewportWidget::keyPressEvent(QKeyEvent *e)
{
    if (e->key() == Qt::Key_R) {
        m_camera.reset();
        update();
    } else if (e->key() == Qt::Key_F) {
        frameAll();
    } else {
        QOpenGLWidget::keyPressEvent(e);
    }
}

} // namespace mpml3d::viewport
