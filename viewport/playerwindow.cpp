#include "playerwindow.h"

#include "viewport/playerscene.h"
#include "viewport/viewportwidget.h"

#include <QComboBox>
#include <QLabel>
#include <QToolBar>

namespace mpml3d::viewport {

PlayerWindow::PlayerWindow(Loader load, QWidget *parent)
    : QMainWindow(parent), m_load(std::move(load))
{
    m_view = new ViewportWidget;
    setCentralWidget(m_view);
    QToolBar *bar = addToolBar(tr("Transport"));
    bar->setObjectName(QStringLiteral("transport"));
    m_playPause = bar->addAction(tr("Pause"), this, [this] { setRunning(!m_running); });
    m_playPause->setShortcut(Qt::Key_Space);
    bar->addAction(tr("Restart"), this, [this] { restart(); });
    QAction *step = bar->addAction(tr("Step"), this, &PlayerWindow::stepOnce);
    step->setShortcut(Qt::Key_Period);
    m_speedBox = new QComboBox;
    for (double s : {0.1, 0.25, 0.5, 1.0, 1.5, 2.0})
        m_speedBox->addItem(QStringLiteral("%1\u00d7").arg(s), s);
    m_speedBox->setCurrentIndex(3);
    connect(m_speedBox, &QComboBox::activated, this,
            [this](int i) { m_speed = m_speedBox->itemData(i).toDouble(); });
    bar->addWidget(m_speedBox);
    m_clock = new QLabel;
    m_clock->setMinimumWidth(110);
    bar->addWidget(m_clock);

    QToolBar *show = addToolBar(tr("Overlays"));
    show->setObjectName(QStringLiteral("overlays"));
    const OverlayOptions o = m_view->overlays();
    auto toggle = [&](const QString &name, bool on) {
        QAction *a = show->addAction(name);
        a->setCheckable(true);
        a->setChecked(on);
        connect(a, &QAction::toggled, this, &PlayerWindow::overlaysChanged);
        return a;
    };
    m_skeleton = toggle(tr("Skeleton"), o.skeleton);
    m_gaze = toggle(tr("Gaze"), o.gazeRays);
    m_subtitles = toggle(tr("Subtitles"), o.subtitles);
    m_bubbles = toggle(tr("Bubbles"), o.bubbles);
    m_status = toggle(tr("Tasks"), o.status);
    show->addSeparator();
    QAction *dq = show->addAction(tr("Dual quaternion"));
    dq->setCheckable(true);
    dq->setToolTip(tr("Dual quaternion skinning instead of linear blend skinning"));
    connect(dq, &QAction::toggled, this, [this](bool on) {
        m_view->setSkinning(on ? SceneRenderer::Skinning::DualQuaternion
                               : SceneRenderer::Skinning::LinearBlend);
    });

    connect(&m_timer, &QTimer::timeout, this, &PlayerWindow::tick);
    m_timer.start(16);
    resize(960, 720);
}

PlayerWindow::~PlayerWindow() = default;

bool PlayerWindow::restart()
{
    auto next = m_load();
    if (!next) return false;
    m_player = std::move(next);
    m_player->start();
    m_owed = 0;
    m_wall.restart();
    present(true);
    return true;
}

void PlayerWindow::setSpeed(double speed)
{
    m_speed = speed;
    const int i = m_speedBox->findData(speed);
    if (i >= 0) m_speedBox->setCurrentIndex(i);
}

void PlayerWindow::setRunning(bool running)
{
    m_running = running;
    m_playPause->setText(running ? tr("Pause") : tr("Play"));
    m_wall.restart();
}

void PlayerWindow::setOverlays(const OverlayOptions &o)
{
    m_skeleton->setChecked(o.skeleton);
    m_gaze->setChecked(o.gazeRays);
    m_subtitles->setChecked(o.subtitles);
    m_bubbles->setChecked(o.bubbles);
    m_status->setChecked(o.status);
    overlaysChanged();
}

void PlayerWindow::stepOnce()
{
    setRunning(false);
    if (m_player) m_player->step();
    present(true);
}

void PlayerWindow::tick()
{
    if (!m_player) return;
    if (!m_running) {
        m_wall.restart();
        return;
    }
    m_owed += double(m_wall.restart()) / 1000.0 * m_speed;
    // Fixed steps, as headless: the same script gives the same motion at any frame rate.
    const double step = 1.0 / 60;
    bool stepped = false;
    while (m_owed >= step) {
        m_player->step();
        m_owed -= step;
        stepped = true;
    }
    present(stepped);
}

void PlayerWindow::present(bool redraw)
{
    if (!m_player) return;
    if (redraw) m_view->setScene(PlayerScene::of(*m_player));
    m_clock->setText(QStringLiteral("  %1 s%2")
                         .arg(m_player->time(), 0, 'f', 2)
                         .arg(m_player->finished() ? tr("  (end)") : QString()));
}

void PlayerWindow::overlaysChanged()
{
    OverlayOptions o;
    o.skeleton = m_skeleton->isChecked();
    o.gazeRays = m_gaze->isChecked();
    o.subtitles = m_subtitles->isChecked();
    o.bubbles = m_bubbles->isChecked();
    o.status = m_status->isChecked();
    m_view->setOverlays(o);
}

} // namespace mpml3d::viewport
