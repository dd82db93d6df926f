#pragma once

#include "mpml/diagnostic.h"

#include <QWidget>

#include <utility>

class QTreeWidget;
class QTreeWidgetItem;
class QPushButton;
class QLabel;

namespace mpml3d::editor {

/// The Problems pane: the diagnostics of the current document, errors first; a click
/// jumps to the place, and a diagnostic that has a fix offers it (button, context menu,
/// or double-click on the fix line), and where several diagnostics of one kind have fixes,
/// "Fix all" applies them all in one step.
class ProblemsPane : public QWidget
{
    Q_OBJECT

public:
    explicit ProblemsPane(QWidget *parent = nullptr);
    void setDiagnostics(const QString &fileName, const Diagnostics &diagnostics);
    /// No diagnostics because the document was not checked; the summary says `why`.
    void setNotChecked(const QString &why);
    /// The line above the list: "No problems", "N errors, M warnings" or why nothing was checked.
    QString summary() const;
    int count() const;
    /// Activates the row as a click would.
    void activate(int row);
    /// The fixes of every diagnostic of `code` in one (edits that repeat or overlap
    /// another once), and how many diagnostics it fixes.
    std::pair<Fix, int> fixAll(const QString &code) const;

Q_SIGNALS:
    void jumpTo(qsizetype byteOffset);
    void fixRequested(const mpml3d::Fix &fix);

private:
    void current(QTreeWidgetItem *item);
    QTreeWidget *m_tree;
    QPushButton *m_fix, *m_fixAll;
    QLabel *m_summary;
    Diagnostics m_diagnostics;
};

} // namespace mpml3d::editor
