#pragma once

#include "player/inputscript.h"

#include <QWidget>

#include <memory>

class QVBoxLayout;

namespace mpml3d {
class Document;
}
namespace mpml3d::player {
class Player;
}

namespace mpml3d::editor {

/// Simulated user input (thesis 6.3.2): controls for the user entities' states — a
/// sentence that arrives as saysWord word by word, an attention slider, emotion and gazeAt
/// choices, the author's own states by their type — and a "fire" button per perception.
/// What is given while it runs can be recorded in the input file format and replayed.
class InputPanel : public QWidget
{
    Q_OBJECT

public:
    explicit InputPanel(QWidget *parent = nullptr);
    /// The presentation whose user entities and perceptions the controls are for, and the
    /// player they act on (null: nothing runs, the controls are disabled). Not `newRun`: the
    /// same run played again (a rewind), whose recording stays.
    void setPresentation(std::shared_ptr<const Document> document, player::Player *player,
                         bool newRun = true);

    /// A sentence said by a user entity: its words arrive as saysWord, one every 0.35 s.
    void say(const QString &entity, const QString &sentence);
    /// A state of a user entity takes a value now.
    void set(const QString &entity, const QString &state, const player::InputValue &value);
    /// Fires a perception now.
    bool fire(const QString &perception);
    /// Records a change made elsewhere (the state inspector) too.
    void note(const QString &entity, const QString &state, const QString &valueText);

    /// The input given since the start, in the input file format (`2.5 user.saysWord "x"`).
    QString recorded() const;
    void clearRecording() { m_recorded.clear(); }

    static constexpr double kWordGap = 0.35; ///< seconds between the words of a sentence

Q_SIGNALS:
    /// The user asked to replay an input file (the main window restarts with it).
    void replayRequested(const QString &inputFile);

private:
    void rebuild();
    void record(double time, const QString &entity, const QString &state, const QString &value);

    std::shared_ptr<const Document> m_document;
    player::Player *m_player = nullptr;
    QWidget *m_controls = nullptr;
    QVBoxLayout *m_layout = nullptr;
    QStringList m_recorded;
};

} // namespace mpml3d::editor
