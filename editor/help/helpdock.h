#pragma once

#include "helptopic.h"

#include <QDockWidget>
#include <QHash>

class QLabel;
class QLineEdit;
class QTextBrowser;
class QTextBlock;
class QUrl;

namespace mpml3d::editor {

/// The language reference inside the IDE: its Markdown rendered (QTextBrowser), searched
/// with the find field, its links followed (sections in place, the web in the browser),
/// and its examples inserted into the editor or copied (context menu).
class HelpDock : public QDockWidget
{
    Q_OBJECT

public:
    explicit HelpDock(QWidget *parent = nullptr);

    /// Reads and renders the Markdown file at `path` (the language reference); false, with
    /// the reason shown in the dock, when it cannot be read.
    bool load(const QString &path);

    /// Goes to the section of `topic` (an element's, a command's; an attribute's or a
    /// state's row, selected); false when the reference has none: then the view stays.
    bool showTopic(const HelpTopic &topic);

    /// Goes to the section whose anchor (GitHub's: "entity-type-human") is `anchor`.
    bool showSection(const QString &anchor);

    /// The anchor of the section gone to last ("task"), empty at the start.
    QString currentSection() const { return m_section; }

    /// The text of the example (a fenced code block) at a position of the rendered
    /// document, or an empty string when there is none there.
    QString exampleAt(int position) const;

    /// Finds `text` after the cursor (wrapping around); false when it is nowhere.
    bool find(const QString &text);

    QTextBrowser *browser() const { return m_browser; }
    QLineEdit *searchField() const { return m_search; }

signals:
    /// The user asked for the example to go into the editor.
    void insertExample(const QString &text);

private:
    void indexHeadings();
    void goTo(const QTextBlock &block, const QString &anchor);
    void followLink(const QUrl &url);
    void showContextMenu(const QPoint &pos);

    QTextBrowser *m_browser = nullptr;
    QLineEdit *m_search = nullptr;
    QLabel *m_status = nullptr;
    QHash<QString, int> m_anchors; ///< section anchor -> position of its heading
    QString m_section;
};

/// GitHub's anchor of a heading's text: lower case, punctuation dropped, spaces as '-'.
QString headingAnchor(const QString &heading);

} // namespace mpml3d::editor
