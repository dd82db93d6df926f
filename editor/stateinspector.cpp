#include "stateinspector.h"

#include "player/events.h"
#include "player/player.h"

#include <QHeaderView>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <cmath>
#include <functional>

namespace mpml3d::editor {

namespace {

/// The input a typed text makes for a state of `type`; nullopt if it does not fit.
std::optional<player::InputValue> parseTyped(lang::StateType type, const QString &text)
{
    player::InputValue v;
    const QString t = text.trimmed();
    switch (type) {
    case lang::StateType::Float:
    case lang::StateType::Int: {
        bool ok = false;
        v.type = player::InputValue::Type::Number;
        v.number = t.toDouble(&ok);
        if (!ok || (type == lang::StateType::Int && v.number != std::floor(v.number)))
            return std::nullopt;
        return v;
    }
    case lang::StateType::Bool:
        if (t != u"true" && t != u"false") return std::nullopt;
        v.type = player::InputValue::Type::Bool;
        v.boolean = t == u"true";
        return v;
    case lang::StateType::String:
        v.type = player::InputValue::Type::String;
        v.text =
            t.startsWith(u'"') && t.endsWith(u'"') && t.size() >= 2 ? t.mid(1, t.size() - 2) : t;
        return v;
    }
    return std::nullopt;
}

/// Hands the player's state changes to the inspector.
class StateObserver : public player::PlayerObserver
{
public:
    explicit StateObserver(std::function<void(const player::StateChangeEvent &)> fn)
        : m_fn(std::move(fn))
    {
    }
    void stateChanged(const player::StateChangeEvent &e) override { m_fn(e); }

private:
    std::function<void(const player::StateChangeEvent &)> m_fn;
};

} // namespace

StateInspector::~StateInspector() = default;

StateInspector::StateInspector(QWidget *parent)
    : QWidget(parent), m_tree(new QTreeWidget),
      m_observer(std::make_unique<StateObserver>(
          [this](const player::StateChangeEvent &e) { changed(e); }))
{
    m_tree->setColumnCount(3);
    m_tree->setHeaderLabels({tr("State"), tr("Value"), tr("Type")});
    m_tree->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_tree->setToolTip(tr("Double-click a value to change it while the presentation runs: the "
                          "change counts as user input."));
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_tree);
    connect(m_tree, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem *item, int column) {
        if (m_updating || column != 1 || !item->parent()) return;
        const QString entity = item->parent()->text(0), state = item->text(0);
        if (!edit(entity, state, item->text(1))) refresh(); // not of its type: back to the value
    });
}

void StateInspector::setPlayer(player::Player *player)
{
    m_player = player;
    m_updating = true;
    m_tree->clear();
    m_items.clear();
    if (player) {
        const StateStore &states = player->states();
        QHash<QString, QTreeWidgetItem *> entities;
        m_items.resize(size_t(states.slotCount()), nullptr);
        for (int s = 0; s < states.slotCount(); ++s) {
            const auto &slot = states.at(s);
            QTreeWidgetItem *&parent = entities[slot.entity];
            if (!parent) {
                parent = new QTreeWidgetItem(m_tree, {slot.entity});
                parent->setExpanded(true);
            }
            auto *item = new QTreeWidgetItem(
                parent, {slot.state, QString(), lang::stateTypeName(slot.value.type)});
            item->setFlags(item->flags() | Qt::ItemIsEditable);
            m_items[size_t(s)] = item;
        }
    }
    m_updating = false;
    refresh();
}

void StateInspector::refresh()
{
    if (!m_player) return;
    m_updating = true;
    const StateStore &states = m_player->states();
    for (int s = 0; s < states.slotCount() && s < int(m_items.size()); ++s) {
        const QString v = states.value(s).toJson();
        if (m_items[size_t(s)]->text(1) != v) m_items[size_t(s)]->setText(1, v);
    }
    m_updating = false;
}

void StateInspector::changed(const player::StateChangeEvent &e)
{
    // Only the player shown: its slots are the rows (a player being loaded reports its
    // first changes before it is shown; setPlayer() then reads them).
    if (!m_player || e.slot < 0 || e.slot >= int(m_items.size())) return;
    QTreeWidgetItem *item = m_items[size_t(e.slot)];
    if (item->text(0) != e.state || item->parent()->text(0) != e.entity) return;
    const QString v = e.value.toJson();
    if (item->text(1) == v) return;
    m_updating = true;
    item->setText(1, v);
    m_updating = false;
}

QTreeWidgetItem *StateInspector::itemOf(const QString &entity, const QString &state) const
{
    if (!m_player) return nullptr;
    const int s = m_player->states().slot(entity, state);
    return s >= 0 && s < int(m_items.size()) ? m_items[size_t(s)] : nullptr;
}

QString StateInspector::shown(const QString &entity, const QString &state) const
{
    const QTreeWidgetItem *i = itemOf(entity, state);
    return i ? i->text(1) : QString();
}

bool StateInspector::edit(const QString &entity, const QString &state, const QString &text)
{
    if (!m_player) return false;
    const int s = m_player->states().slot(entity, state);
    if (s < 0) return false;
    const auto value = parseTyped(m_player->states().at(s).value.type, text);
    if (!value) return false;
    player::InputEvent e;
    e.time = m_player->time();
    e.entity = entity;
    e.state = state;
    e.value = *value;
    m_player->inject(e);
    Q_EMIT edited(entity, state, value->toString());
    return true;
}

} // namespace mpml3d::editor
