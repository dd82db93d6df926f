#pragma once

#include "viewport/orbitcamera.h"
#include "viewport/playerscene.h"

#include <QOpenGLWidget>

namespace mpml3d::viewport {

class Selection;

/// The interactive viewport (thesis 6.3.1): draws the scene it is given with SceneRenderer
/// and the overlays on top. Drag with the left button to orbit around the centre (the
/// selected agent once one is framed), with the middle button (or Shift) to pan; wheel to
/// zoom; R restores the initial view; F frames the selection (everything if nothing is
/// selected), A or Home frames everything. A click on a joint selects it (with the
/// skeleton shown; otherwise the agent it belongs to), a click on nothing clears.
class ViewportWidget : public QOpenGLWidget
{
    Q_OBJECT

public:
    explicit ViewportWidget(QWidget *parent = nullptr);
    ~ViewportWidget() override;

    /// What to draw; the widget repaints. The first scene sets the initial view: the
    /// script's camera if it has one, otherwise one framing everybody.
    void setScene(PlayerScene scene);
    const PlayerScene &scene() const { return m_scene; }
    /// Frames the whole scene and makes that the view R restores.
    void frameAll();
    /// Frames the selected agent (everything if none) and orbits around it.
    void frameSelected();
    OrbitCamera &orbitCamera() { return m_camera; }

    OverlayOptions overlays() const { return m_overlays; }
    void setOverlays(const OverlayOptions &options);
    /// The selection the viewport shows and changes; by default one of its own.
    Selection *selection() const { return m_selection; }
    void setSelection(Selection *selection);
    /// The joint under the mouse (shown by name while the skeleton is on).
    JointRef hovered() const { return m_hovered; }

    /// Linear blend (default) or dual quaternion skinning.
    void setSkinning(SceneRenderer::Skinning s);
    SceneRenderer::Skinning skinning() const { return m_skinning; }

    /// The last OpenGL problem (shader compilation), empty if none.
    QString error() const { return m_error; }

protected:
    void initializeGL() override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent *e) override;
    void mouseMoveEvent(QMouseEvent *e) override;
    void mouseReleaseEvent(QMouseEvent *e) override;
    void wheelEvent(QWheelEvent *e) override;
    void keyPressEvent(QKeyEvent *e) override;

private:
    std::unique_ptr<SceneRenderer> m_renderer;
    PlayerScene m_scene;
    bool m_framed = false;
    OrbitCamera m_camera;
    OverlayOptions m_overlays;
    SceneRenderer::Skinning m_skinning = SceneRenderer::Skinning::LinearBlend;
    Selection *m_selection = nullptr;
    JointRef m_hovered;
    QPointF m_last, m_pressed;
    bool m_dragged = false;
    QString m_error;
};

} // namespace mpml3d::viewport
