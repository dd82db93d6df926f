#include "playerwindow.h"

#include "audio/speechaudio.h"
#include "viewport/playerscene.h"
#include "viewport/viewportwidget.h"

#include <QComboBox>
#include <QLabel>
#include <QStatusBar>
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
    for (double s : player::kPlaybackSpeeds)
        m_speedBox->addItem(QStringLiteral("%1\u00d7").arg(s), s);
    m_speedBox->setCurrentIndex(m_speedBox->findData(1.0));
    connect(m_speedBox, &QComboBox::activated, this,
            [this](int i) { m_playback.setSpeed(m_speedBox->itemData(i).toDouble()); });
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

    connect(&m_playback, &player::Playback::stepped, this, &PlayerWindow::present);
    connect(&m_playback, &player::Playback::runningChanged, this,
            [this](bool running) { m_playPause->setText(running ? tr("Pause") : tr("Play")); });
    connect(&m_playback, &player::Playback::finished, this, &PlayerWindow::present);
    // The speech is heard, and the playback follows the sound; without a device the status
    // bar says so once.
    m_sound = new audio::SpeechAudio(&m_playback, this);
    connect(m_sound, &audio::SpeechAudio::message, this,
            [this](const QString &text) { statusBar()->showMessage(text, 10000); });
    resize(960, 720);
}

PlayerWindow::~PlayerWindow() = default;

bool PlayerWindow::restart()
{
    auto next = m_load();
    if (!next) return false;
    m_playback.load(std::move(next), m_running);
    return true;
}

void PlayerWindow::setSpeed(double speed)
{
    m_playback.setSpeed(speed);
    const int i = m_speedBox->findData(speed);
    if (i >= 0) m_speedBox->setCurrentIndex(i);
}

void PlayerWindow::setRunning(bool running)
{
    m_running = running;
    if (running)
        m_playback.play();
    else
        m_playback.pause();
    m_playPause->setText(running ? tr("Pause") : tr("Play"));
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
    m_running = false;
    m_playback.stepOnce();
}

void PlayerWindow::present()
{
    const player::Player *p = m_playback.player();
    if (!p) return;
    m_view->setScene(PlayerScene::of(*p));
    m_clock->setText(QStringLiteral("  %1 s%2")
                         .arg(p->time(), 0, 'f', 2)
                         .arg(p->finished() ? tr("  (end)") : QString()));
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
