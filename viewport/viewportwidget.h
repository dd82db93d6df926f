#pragma once

#include "viewport/orbitcamera.h"

#include <QOpenGLWidget>

#include <functional>

namespace mpml3d::viewport {

/// The interactive viewport: draws the scene it is given with SceneRenderer; drag with
/// the left button to orbit around the centre, with the middle button (or Shift) to pan,
/// wheel to zoom, R to restore the initial view, F to frame everything.
class ViewportWidget : public QOpenGLWidget
{
    Q_OBJECT

public:
    explicit ViewportWidget(QWidget *parent = nullptr);
    ~ViewportWidget() override;

    /// What to draw; the widget repaints. The first scene it gets is framed.
    void setScene(std::vector<CharacterDraw> characters, const glm::vec3 &min,
                  const glm::vec3 &max);
    /// Frames the last scene's bounds and makes that the view R restores.
    void frameAll();
    OrbitCamera &orbitCamera() { return m_camera; }
    /// The last OpenGL problem (shader compilation), empty if none.
    QString error() const { return m_error; }

protected:
    void initializeGL() override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent *e) override;
    void mouseMoveEvent(QMouseEvent *e) override;
    void wheelEvent(QWheelEvent *e) override;
    void keyPressEvent(QKeyEvent *e) override;

private:
    std::unique_ptr<SceneRenderer> m_renderer;
    std::vector<CharacterDraw> m_characters;
    glm::vec3 m_min{-0.5f, 0, -0.5f}, m_max{0.5f, 1.8f, 0.5f};
    bool m_framed = false;
    OrbitCamera m_camera;
    QPointF m_last;
    QString m_error;
};

} // namespace mpml3d::viewport
