#pragma once

#include "mpml/diagnostic.h"

#include <QWidget>

class QTreeWidget;
class QTreeWidgetItem;
class QPushButton;
class QLabel;

namespace mpml3d::editor {

/// The Problems pane: the diagnostics of the current document, errors first; a click
/// jumps to the place, and a diagnostic that has a fix offers it (button, context menu,
/// or double-click on the fix line).
class ProblemsPane : public QWidget
{
    Q_OBJECT

public:
    explicit ProblemsPane(QWidget *parent = nullptr);
    void setDiagnostics(const QString &fileName, const Diagnostics &diagnostics);
    int count() const;
    /// Activates the row as a click would.
    void activate(int row);

Q_SIGNALS:
    void jumpTo(qsizetype byteOffset);
    void fixRequested(const mpml3d::Fix &fix);

private:
    void current(QTreeWidgetItem *item);
    QTreeWidget *m_tree;
    QPushButton *m_fix;
    QLabel *m_summary;
    Diagnostics m_diagnostics;
};

} // namespace mpml3d::editor
