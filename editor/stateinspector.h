#pragma once

#include <QWidget>

class QTreeWidget;
class QTreeWidgetItem;

namespace mpml3d::player {
class Player;
}

namespace mpml3d::editor {

/// The state inspector: every entity's states while the presentation runs, live. A value
/// can be edited while it runs: the edit is user input (Player::inject), so perceptions
/// react to it as they would to the input file.
class StateInspector : public QWidget
{
    Q_OBJECT

public:
    explicit StateInspector(QWidget *parent = nullptr);
    /// The player to show (null: nothing runs); the tree is rebuilt.
    void setPlayer(player::Player *player);
    /// Shows the current values (after each step).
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
    QTreeWidget *m_tree;
    player::Player *m_player = nullptr;
    std::vector<QTreeWidgetItem *> m_items; ///< per state slot
    bool m_updating = false;
};

} // namespace mpml3d::editor
