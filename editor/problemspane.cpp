#include "problemspane.h"

#include <QFileInfo>

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QStyle>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>

namespace mpml3d::editor {

ProblemsPane::ProblemsPane(QWidget *parent) : QWidget(parent)
{
    m_tree = new QTreeWidget;
    m_tree->setColumnCount(3);
    m_tree->setHeaderLabels({tr("Problem"), tr("Place"), tr("Code")});
    m_tree->setRootIsDecorated(false);
    m_tree->setUniformRowHeights(true);
    m_tree->header()->setStretchLastSection(false);
    m_tree->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    // The place (file:line:column) and the code are short: always whole.
    m_tree->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    m_tree->header()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
    m_tree->setContextMenuPolicy(Qt::CustomContextMenu);
    m_fix = new QPushButton(tr("Apply fix"));
    m_fix->setEnabled(false);
    m_fixAll = new QPushButton(tr("Fix all"));
    m_fixAll->setObjectName(QStringLiteral("fixAll"));
    m_fixAll->setEnabled(false);
    m_summary = new QLabel;
    auto *bar = new QHBoxLayout;
    bar->addWidget(m_summary, 1);
    bar->addWidget(m_fix);
    bar->addWidget(m_fixAll);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addLayout(bar);
    layout->addWidget(m_tree);
    connect(m_tree, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem *i) { current(i); });
    connect(m_tree, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *i) { current(i); });
    connect(m_tree, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem *i) {
        const int row = i ? i->data(0, Qt::UserRole).toInt() : -1;
        m_fix->setEnabled(row >= 0 && row < m_diagnostics.size() && m_diagnostics[row].fix);
        if (m_fix->isEnabled()) m_fix->setText(m_diagnostics[row].fix->title);
        const int all = m_fix->isEnabled() ? fixAll(m_diagnostics[row].code).second : 0;
        m_fixAll->setEnabled(all > 1);
        m_fixAll->setText(all > 1 ? tr("Fix all %1 in this file").arg(all) : tr("Fix all"));
    });
    connect(m_fixAll, &QPushButton::clicked, this, [this] {
        const QTreeWidgetItem *i = m_tree->currentItem();
        const int row = i ? i->data(0, Qt::UserRole).toInt() : -1;
        if (row < 0 || row >= m_diagnostics.size()) return;
        const auto [fix, n] = fixAll(m_diagnostics[row].code);
        if (n > 0) Q_EMIT fixRequested(fix);
    });
    connect(m_fix, &QPushButton::clicked, this, [this] {
        const QTreeWidgetItem *i = m_tree->currentItem();
        const int row = i ? i->data(0, Qt::UserRole).toInt() : -1;
        if (row >= 0 && row < m_diagnostics.size() && m_diagnostics[row].fix)
            Q_EMIT fixRequested(*m_diagnostics[row].fix);
    });
    connect(m_tree, &QWidget::customContextMenuRequested, this, [this](const QPoint &at) {
        const QTreeWidgetItem *i = m_tree->itemAt(at);
        const int row = i ? i->data(0, Qt::UserRole).toInt() : -1;
        if (row < 0 || row >= m_diagnostics.size() || !m_diagnostics[row].fix) return;
        QMenu menu;
        const Fix fix = *m_diagnostics[row].fix;
        menu.addAction(fix.title, this, [this, fix] { Q_EMIT fixRequested(fix); });
        if (const std::pair<Fix, int> all = fixAll(m_diagnostics[row].code); all.second > 1)
            menu.addAction(tr("Fix all %1 in this file").arg(all.second), this,
                           [this, fix = all.first] { Q_EMIT fixRequested(fix); });
        menu.exec(m_tree->viewport()->mapToGlobal(at));
    });
}

void ProblemsPane::setDiagnostics(const QString &fileName, const Diagnostics &diagnostics)
{
    m_diagnostics = diagnostics;
    m_tree->clear();
    int errors = 0, warnings = 0;
    for (qsizetype k = 0; k < diagnostics.size(); ++k) {
        const Diagnostic &d = diagnostics[k];
        auto *item = new QTreeWidgetItem(m_tree);
        const QStyle::StandardPixmap icon =
            d.severity == Severity::Error     ? QStyle::SP_MessageBoxCritical
            : d.severity == Severity::Warning ? QStyle::SP_MessageBoxWarning
                                              : QStyle::SP_MessageBoxInformation;
        item->setIcon(0, style()->standardIcon(icon));
        item->setText(0, d.message + (d.fix ? QStringLiteral("  (fix available)") : QString()));
        item->setToolTip(0, d.message);
        item->setText(1, QStringLiteral("%1:%2:%3")
                             .arg(QFileInfo(fileName).fileName())
                             .arg(d.range.start.line)
                             .arg(d.range.start.column));
        item->setText(2, d.code);
        item->setData(0, Qt::UserRole, int(k));
        errors += d.severity == Severity::Error;
        warnings += d.severity == Severity::Warning;
    }
    m_summary->setText(diagnostics.isEmpty()
                           ? tr("No problems")
                           : tr("%1 errors, %2 warnings").arg(errors).arg(warnings));
    m_fix->setEnabled(false);
    m_fix->setText(tr("Apply fix"));
    m_fixAll->setEnabled(false);
    m_fixAll->setText(tr("Fix all"));
}

void ProblemsPane::setNotChecked(const QString &why)
{
    setDiagnostics(QString(), {});
    m_summary->setText(why);
}

QString ProblemsPane::summary() const
{
    return m_summary->text();
}

std::pair<Fix, int> ProblemsPane::fixAll(const QString &code) const
{
    Fix all;
    int fixed = 0;
    for (const Diagnostic &d : m_diagnostics) {
        if (d.code != code || !d.fix) continue;
        for (const TextEdit &e : d.fix->edits) {
            // A pair's two diagnostics carry the same two edits: each is made once.
            const auto overlaps = [&e](const TextEdit &x) {
                return x.range.start.offset <
                           std::max(e.range.end.offset, e.range.start.offset + 1) &&
                       e.range.start.offset <
                           std::max(x.range.end.offset, x.range.start.offset + 1);
            };
            if (std::none_of(all.edits.cbegin(), all.edits.cend(), overlaps)) all.edits.append(e);
        }
        ++fixed;
    }
    all.title = tr("Fix all %1 in this file").arg(fixed);
    return {all, fixed};
}

int ProblemsPane::count() const
{
    return m_tree->topLevelItemCount();
}

void ProblemsPane::activate(int row)
{
    if (row < 0 || row >= m_tree->topLevelItemCount()) return;
    m_tree->setCurrentItem(m_tree->topLevelItem(row));
    current(m_tree->topLevelItem(row));
}

void ProblemsPane::current(QTreeWidgetItem *item)
{
    const int row = item ? item->data(0, Qt::UserRole).toInt() : -1;
    if (row >= 0 && row < m_diagnostics.size() && m_diagnostics[row].range.start.offset >= 0)
        Q_EMIT jumpTo(m_diagnostics[row].range.start.offset);
}

} // namespace mpml3d::editor
