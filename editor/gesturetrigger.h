#pragma once

#include <QHash>
#include <QWidget>

#include <cstdint>
#include <vector>

class QCheckBox;
class QComboBox;
class QGridLayout;
class QSlider;
class QLabel;
class QVBoxLayout;

namespace mpml3d::player {
class Playback;
class Player;
} // namespace mpml3d::player

namespace mpml3d::editor {

/// The Gesture Trigger panel (thesis 6.3.1): a button per gesture of the selected agent's
/// catalog that plays it on the agent's engine channel now, with the adverbs set by the
/// sliders; Anytime Interruption (cut in rather than queue), Stop (and the S key), the
/// transition variant, Repeat, Slow motion, Secondary motion and the transition duration
/// scale. It acts on the running presentation's bodies directly, as the thesis's tool does.
/// Its size does not follow what it shows: the controls scroll in a small dock, and room
/// for the most adverbs any gesture of the agent has is kept, so that choosing a gesture
/// moves no button.
class GestureTrigger : public QWidget
{
    Q_OBJECT

public:
    explicit GestureTrigger(player::Playback *playback, QWidget *parent = nullptr);
    /// The running player (null: nothing runs); the agent list is rebuilt.
    void setPlayer(player::Player *player);
    /// Selects the agent whose catalog the buttons show.
    void selectAgent(const QString &agent);
    QString agent() const;

    /// What a click on a gesture's button does; false if the agent has no such gesture.
    bool trigger(const QString &gesture);
    /// Stops what the agent performs (a graceful transition to rest or to what is queued).
    void stop();
    void setInterrupt(bool on);
    void setRepeat(bool on);
    void setAdverb(const QString &name, float value);
    QStringList gestureButtons() const;
    /// The adverb sliders shown now (for the gesture triggered last), by name.
    QStringList adverbRows() const;

Q_SIGNALS:
    /// Something the user should know about a click (for the status bar).
    void message(const QString &text);

private:
    void rebuildGestures();
    void applySettings();
    void showAdverbs(const QString &gesture);

    player::Playback *m_playback;
    player::Player *m_player = nullptr;
    QComboBox *m_agent, *m_variant;
    QCheckBox *m_interrupt, *m_repeat, *m_slow, *m_secondary;
    QSlider *m_scale;
    QLabel *m_scaleLabel;
    QGridLayout *m_buttons;
    QVBoxLayout *m_adverbs;
    QLabel *m_adverbTitle;
    struct AdverbRow
    {
        QLabel *label;
        QSlider *slider;
        QString name;
        float lo = 0, hi = 1;
    };
    std::vector<AdverbRow> m_rows; ///< as many as the agent's gestures have adverbs at most
    QString m_adverbGesture;
    QHash<QString, float> m_adverbValues; ///< by adverb name, kept across gestures
    std::uint64_t m_triggered = 0;        ///< the engine id of the gesture triggered last
};

} // namespace mpml3d::editor
