#include "eventlog.h"

#include "player/trace.h"

#include <QHeaderView>
#include <QLineEdit>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

namespace mpml3d::editor {

int EventModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : int(m_events.size());
}

int EventModel::columnCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : 5;
}

QVariant EventModel::headerData(int section, Qt::Orientation o, int role) const
{
    if (o != Qt::Horizontal || role != Qt::DisplayRole) return {};
    static const char *names[] = {"Time", "Event", "Name", "Entity", "Details"};
    return tr(names[section]);
}

QVariant EventModel::data(const QModelIndex &index, int role) const
{
    if (!index.isValid() || role != Qt::DisplayRole) return {};
    const player::TraceEvent &e = m_events[size_t(index.row())];
    switch (index.column()) {
    case 0:
        return QString::number(e.time, 'f', 3);
    case 1:
        return e.kind;
    case 2: {
        // A gesture's events name it in their `gesture` field.
        const QString name = e.value(u"name");
        return name.isEmpty() ? e.value(u"gesture") : name;
    }
    case 3:
        return e.value(u"entity");
    default: {
        // The values as text (a word as said, not as a JSON string).
        const bool unnamed = e.value(u"name").isEmpty();
        QStringList rest;
        for (const player::TraceEvent::Field &f : e.fields)
            if (f.key != u"name" && f.key != u"entity" && !(f.key == u"gesture" && unnamed))
                rest << f.key + u'=' + f.text;
        return rest.join(QStringLiteral("  "));
    }
    }
}

void EventModel::append(const player::TraceEvent &e)
{
    beginInsertRows({}, int(m_events.size()), int(m_events.size()));
    m_events.push_back(e);
    endInsertRows();
}

void EventModel::clear()
{
    beginResetModel();
    m_events.clear();
    endResetModel();
}

int EventModel::lineOf(const player::TraceEvent &e)
{
    return e.value(u"line").toInt();
}

EventLog::~EventLog() = default;

EventLog::EventLog(QWidget *parent) : QWidget(parent), m_model(new EventModel(this))
{
    m_observer = std::make_unique<player::FunctionObserver>(
        [model = m_model](const player::TraceEvent &e) { model->append(e); });
    m_proxy = new QSortFilterProxyModel(this);
    m_proxy->setSourceModel(m_model);
    m_proxy->setFilterKeyColumn(-1);
    m_proxy->setFilterCaseSensitivity(Qt::CaseInsensitive);
    m_view = new QTableView;
    m_view->setModel(m_proxy);
    m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_view->verticalHeader()->hide();
    m_view->verticalHeader()->setDefaultSectionSize(20);
    m_view->horizontalHeader()->setStretchLastSection(true);
    m_view->setColumnWidth(0, 60);
    m_view->setColumnWidth(1, 120);
    m_filter = new QLineEdit;
    m_filter->setPlaceholderText(tr("Filter events (e.g. task., yuki, gesture)"));
    m_filter->setClearButtonEnabled(true);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_filter);
    layout->addWidget(m_view);
    connect(m_filter, &QLineEdit::textChanged, this, &EventLog::setFilter);
    connect(m_view, &QTableView::clicked, this,
            [this](const QModelIndex &i) { activate(i.row()); });
    // Follow the newest event unless the user scrolled up to read.
    connect(m_model, &QAbstractItemModel::rowsInserted, this, [this] {
        if (m_filter->text().isEmpty()) m_view->scrollToBottom();
    });
}

void EventLog::setFilter(const QString &text)
{
    if (m_filter->text() != text) m_filter->setText(text);
    m_proxy->setFilterFixedString(text);
}

int EventLog::shownCount() const
{
    return m_proxy->rowCount();
}

void EventLog::activate(int shownRow)
{
    const QModelIndex source = m_proxy->mapToSource(m_proxy->index(shownRow, 0));
    if (!source.isValid()) return;
    if (const int line = EventModel::lineOf(m_model->at(source.row())); line > 0)
        Q_EMIT jumpToLine(line);
}

} // namespace mpml3d::editor
