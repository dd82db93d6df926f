#pragma once

#include "player/trace.h"

#include <QAbstractTableModel>
#include <QWidget>

#include <memory>
#include <vector>

class QLineEdit;
class QSortFilterProxyModel;
class QTableView;

namespace mpml3d::editor {

/// The trace of the running presentation as a table: time, event, name, entity and the
/// other fields, made from the player's typed events (each row keeps its activity id and
/// its fields as text; nothing is parsed back from JSON).
class EventModel : public QAbstractTableModel
{
    Q_OBJECT

public:
    using QAbstractTableModel::QAbstractTableModel;
    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role) const override;
    QVariant headerData(int section, Qt::Orientation o, int role) const override;

    void append(const player::TraceEvent &e);
    void clear();
    const player::TraceEvent &at(int row) const { return m_events[size_t(row)]; }
    /// The script line an event names (its `line` field), 0 if none.
    static int lineOf(const player::TraceEvent &e);

private:
    std::vector<player::TraceEvent> m_events;
};

/// The Event log pane: the table, filtered by what the filter field holds (any column); a
/// click on an event with a source line jumps there.
class EventLog : public QWidget
{
    Q_OBJECT

public:
    explicit EventLog(QWidget *parent = nullptr);
    ~EventLog() override;
    /// What the player reports to: each event with a trace line becomes a row.
    player::PlayerObserver *observer() const { return m_observer.get(); }
    void clear() { m_model->clear(); }
    void setFilter(const QString &text);
    EventModel *model() const { return m_model; }
    /// Rows shown after filtering.
    int shownCount() const;
    /// Clicks the shown row as the user would.
    void activate(int shownRow);

Q_SIGNALS:
    void jumpToLine(int line);

private:
    EventModel *m_model;
    QSortFilterProxyModel *m_proxy;
    QTableView *m_view;
    QLineEdit *m_filter;
    std::unique_ptr<player::PlayerObserver> m_observer;
};

} // namespace mpml3d::editor
