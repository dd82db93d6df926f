#pragma once

#include "player/playback.h"
#include "viewport/overlays.h"

#include <QMainWindow>

#include <functional>
#include <memory>

class QAction;
class QLabel;
class QComboBox;

namespace mpml3d::audio {
class SpeechAudio;
}

namespace mpml3d::viewport {

class ViewportWidget;

/// The MPML3D Player of thesis 6.3: a window with only the viewport and transport controls
/// (play/pause, restart, step, speed) and the overlay switches. The presentation runs in
/// the player's fixed steps (player::Playback, as in the IDE), so that it moves as it would
/// headless, paced by the audio device that speaks it (audio::SpeechAudio), or by the wall
/// clock where there is none or the speed is not 1x.
class PlayerWindow : public QMainWindow
{
    Q_OBJECT

public:
    /// `load` builds the player afresh (on start and on Restart); nullptr when the file
    /// no longer checks.
    using Loader = std::function<std::unique_ptr<player::Player>()>;
    explicit PlayerWindow(Loader load, QWidget *parent = nullptr);
    ~PlayerWindow() override;

    /// Loads and starts the presentation; false if it could not be loaded.
    bool restart();
    void setSpeed(double speed);
    void setRunning(bool running);
    /// Switches overlays on and off (the toolbar follows).
    void setOverlays(const OverlayOptions &options);
    /// Advances by one player step (pausing first).
    void stepOnce();

    ViewportWidget *viewport() const { return m_view; }
    player::Player *player() const { return m_playback.player(); }
    /// The speech output (audio/speechaudio.h): what is heard and the clock it gives.
    audio::SpeechAudio *sound() const { return m_sound; }

private:
    void present();
    void overlaysChanged();

    Loader m_load;
    player::Playback m_playback;
    ViewportWidget *m_view = nullptr;
    audio::SpeechAudio *m_sound = nullptr;
    QAction *m_playPause = nullptr;
    QLabel *m_clock = nullptr;
    QComboBox *m_speedBox = nullptr;
    QAction *m_skeleton = nullptr, *m_gaze = nullptr, *m_subtitles = nullptr, *m_bubbles = nullptr,
            *m_status = nullptr;
    bool m_running = true; ///< what the user chose: a restart keeps it
};

} // namespace mpml3d::viewport
