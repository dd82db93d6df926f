#pragma once

#include <QObject>

class QMenu;

namespace mpml3d::editor {

class HelpDock;
class MainWindow;

/// The IDE's help, wired into its main window: the language reference dock (F1: the
/// section of the element, attribute, command or state at the editor's cursor), Help >
/// Examples (the shipped examples, opened as the user's copies), File > New from Template
/// and the About box (version, licences).
class HelpController : public QObject
{
    Q_OBJECT

public:
    /// Adds the dock (hidden until asked for), the Help menu to `window`'s menu bar and the
    /// templates to `fileMenu` (after its first action, New).
    HelpController(MainWindow *window, QMenu *fileMenu);

    HelpDock *dock() const { return m_dock; }

    /// F1: the reference at the topic under the current editor's cursor, or where it was.
    void helpAtCursor();

    /// Inserts `text` at the current editor's cursor (an example of the reference).
    void insertIntoEditor(const QString &text);

    /// The About box's text (rich text): version, Qt and QScintilla, the licences.
    static QString aboutText();

private:
    bool ensureLoaded();

    MainWindow *m_window;
    HelpDock *m_dock;
    bool m_loaded = false;
    bool m_placed = false; ///< put beside the input pane once
};

} // namespace mpml3d::editor
