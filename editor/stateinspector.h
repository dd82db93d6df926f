#pragma once

#include <QWidget>

#include <memory>

class QTreeWidget;
class QTreeWidgetItem;

namespace mpml3d::player {
class Player;
class PlayerObserver;
struct StateChangeEvent;
} // namespace mpml3d::player

namespace mpml3d::editor {

/// The state inspector: every entity's states while the presentation runs, live: it
/// listens to the player's state changes (observer()). A value can be edited while it
/// runs: the edit is user input (Player::inject), so perceptions react to it as they would
/// to the input file.
class StateInspector : public QWidget
{
    Q_OBJECT

public:
    explicit StateInspector(QWidget *parent = nullptr);
    ~StateInspector() override;
    /// What the player (or the playback) reports to: each state change shows at once.
    player::PlayerObserver *observer() const { return m_observer.get(); }
    /// The player to show (null: nothing runs); the tree is rebuilt with its values now.
    void setPlayer(player::Player *player);
    /// Shows the current values of every state again.
    void refresh();
    /// Edits a value as the user would (text as typed: 0.5, true, tomorrow); false if the
    /// state does not exist or the text does not fit its type.
    bool edit(const QString &entity, const QString &state, const QString &text);
    /// The value shown for a state, as displayed.
    QString shown(const QString &entity, const QString &state) const;

Q_SIGNALS:
    /// The user edited a state (recorded by the input panel).
    void edited(const QString &entity, const QString &state, const QString &value);

private:
    QTreeWidgetItem *itemOf(const QString &entity, const QString &state) const;
    /// A state of the player shown changed (its events; others are ignored).
    void changed(const player::StateChangeEvent &e);
    QTreeWidget *m_tree;
    player::Player *m_player = nullptr;
    std::vector<QTreeWidgetItem *> m_items; ///< per state slot
    bool m_updating = false;
    std::unique_ptr<player::PlayerObserver> m_observer;
};

} // namespace mpml3d::editor
