#include "helpdock.h"

#include <QAbstractTextDocumentLayout>
#include <QApplication>
#include <QClipboard>
#include <QDesktopServices>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QScrollBar>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextDocument>
#include <QTextTable>
#include <QVBoxLayout>

namespace mpml3d::editor {

QString headingAnchor(const QString &heading)
{
    QString anchor;
    for (const QChar c : heading.toLower()) {
        if (c.isLetterOrNumber() || c == u'-' || c == u'_')
            anchor += c;
        else if (c == u' ')
            anchor += u'-';
    }
    return anchor;
}

namespace {

bool isCode(const QTextBlock &block)
{
    const QTextBlockFormat f = block.blockFormat();
    return f.hasProperty(QTextFormat::BlockCodeFence) || f.nonBreakableLines();
}

} // namespace

HelpDock::HelpDock(QWidget *parent) : QDockWidget(tr("Language Reference"), parent)
{
    setObjectName(QStringLiteral("help"));
    auto *box = new QWidget;
    auto *layout = new QVBoxLayout(box);
    layout->setContentsMargins(2, 2, 2, 2);
    auto *row = new QHBoxLayout;
    m_search = new QLineEdit;
    m_search->setObjectName(QStringLiteral("helpSearch"));
    m_search->setPlaceholderText(tr("Search the reference (Enter: next)"));
    m_search->setClearButtonEnabled(true);
    m_status = new QLabel;
    row->addWidget(m_search, 1);
    row->addWidget(m_status);
    layout->addLayout(row);
    m_browser = new QTextBrowser;
    m_browser->setObjectName(QStringLiteral("helpBrowser"));
    m_browser->setOpenLinks(false); // sections by our own index, the web by the desktop
    m_browser->setContextMenuPolicy(Qt::CustomContextMenu);
    layout->addWidget(m_browser, 1);
    setWidget(box);
    connect(m_browser, &QTextBrowser::anchorClicked, this, &HelpDock::followLink);
    connect(m_browser, &QWidget::customContextMenuRequested, this, &HelpDock::showContextMenu);
    connect(m_search, &QLineEdit::returnPressed, this, [this] { find(m_search->text()); });
    connect(m_search, &QLineEdit::textEdited, this, [this](const QString &text) {
        // As the user types: from the start of the match so far, so that it grows in place.
        QTextCursor c = m_browser->textCursor();
        c.setPosition(c.selectionStart());
        m_browser->setTextCursor(c);
        find(text);
    });
}

bool HelpDock::load(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        m_browser->setPlainText(
            tr("The language reference cannot be read: %1: %2\n\nThe shipped data is not where "
               "the program looks (mpml3d paths shows where); MPML3D_DATA_DIR or --data-dir "
               "points elsewhere.")
                .arg(path, f.errorString()));
        return false;
    }
    m_browser->setSearchPaths({QFileInfo(path).absolutePath()}); // its pictures
    m_browser->setMarkdown(QString::fromUtf8(f.readAll()));
    indexHeadings();
    m_section.clear();
    return true;
}

void HelpDock::indexHeadings()
{
    m_anchors.clear();
    for (QTextBlock b = m_browser->document()->begin(); b.isValid(); b = b.next())
        if (b.blockFormat().headingLevel() > 0) {
            const QString anchor = headingAnchor(b.text());
            if (!m_anchors.contains(anchor)) m_anchors.insert(anchor, b.position());
        }
}

void HelpDock::goTo(const QTextBlock &block, const QString &anchor)
{
    QTextCursor c(block);
    m_browser->setTextCursor(c);
    // The heading at the top of the view, not just somewhere in it.
    const QRectF r = m_browser->document()->documentLayout()->blockBoundingRect(block);
    m_browser->verticalScrollBar()->setValue(int(r.top()));
    m_section = anchor;
}

bool HelpDock::showSection(const QString &anchor)
{
    const auto it = m_anchors.constFind(anchor);
    if (it == m_anchors.constEnd()) return false;
    show();
    raise();
    goTo(m_browser->document()->findBlock(*it), anchor);
    return true;
}

bool HelpDock::showTopic(const HelpTopic &topic)
{
    using Kind = HelpTopic::Kind;
    QTextDocument *doc = m_browser->document();
    // A row of a table that names `word` (in its first cell), after `from`.
    auto selectRow = [&](const QString &word, int from) {
        QTextCursor c(doc);
        c.setPosition(from);
        for (;;) {
            c = doc->find(word, c,
                          QTextDocument::FindCaseSensitively | QTextDocument::FindWholeWords);
            if (c.isNull()) return false;
            QTextTable *table = c.currentTable();
            if (table && table->cellAt(c).column() == 0) {
                // The section it is in, then the row selected and shown.
                QTextBlock b = c.block();
                while (b.isValid() && b.blockFormat().headingLevel() == 0)
                    b = b.previous();
                if (b.isValid()) goTo(b, headingAnchor(b.text()));
                m_browser->setTextCursor(c);
                m_browser->ensureCursorVisible();
                return true;
            }
        }
    };
    switch (topic.kind) {
    case Kind::None:
        return false;
    case Kind::Element:
        return showSection(headingAnchor(topic.name));
    case Kind::Attribute: {
        const auto it = m_anchors.constFind(headingAnchor(topic.element));
        if (it == m_anchors.constEnd()) return false;
        show();
        raise();
        if (!selectRow(topic.name, *it)) showSection(headingAnchor(topic.element));
        return true;
    }
    case Kind::Command: {
        // The type's own command (scene.startTask), else the first type that has it.
        const QString exact = headingAnchor(topic.element + topic.name);
        for (auto it = m_anchors.constBegin(); it != m_anchors.constEnd(); ++it)
            if (it.key().startsWith(exact)) return showSection(it.key());
        int best = -1;
        QString bestAnchor;
        for (auto it = m_anchors.constBegin(); it != m_anchors.constEnd(); ++it) {
            const QTextBlock b = doc->findBlock(*it);
            const QString text = b.text();
            const qsizetype dot = text.indexOf(u'.'), paren = text.indexOf(u'(');
            if (dot > 0 && paren > dot && text.mid(dot + 1, paren - dot - 1) == topic.name &&
                (best < 0 || *it < best)) {
                best = *it;
                bestAnchor = it.key();
            }
        }
        return best >= 0 && showSection(bestAnchor);
    }
    case Kind::Word:
        if (showSection(headingAnchor(topic.name))) return true;
        show();
        raise();
        return selectRow(topic.name, 0);
    }
    return false;
}

QString HelpDock::exampleAt(int position) const
{
    QTextBlock b = m_browser->document()->findBlock(position);
    if (!b.isValid() || !isCode(b)) return {};
    QTextBlock first = b, last = b;
    while (first.previous().isValid() && isCode(first.previous()))
        first = first.previous();
    while (last.next().isValid() && isCode(last.next()))
        last = last.next();
    QStringList lines;
    for (QTextBlock i = first; i.isValid(); i = i.next()) {
        lines << i.text();
        if (i == last) break;
    }
    return lines.join(u'\n') + u'\n';
}

bool HelpDock::find(const QString &text)
{
    if (text.isEmpty()) {
        m_status->clear();
        return false;
    }
    bool found = m_browser->find(text);
    if (!found) { // on from the start
        QTextCursor c = m_browser->textCursor();
        c.movePosition(QTextCursor::Start);
        m_browser->setTextCursor(c);
        found = m_browser->find(text);
    }
    m_status->setText(found ? QString() : tr("not found"));
    return found;
}

void HelpDock::followLink(const QUrl &url)
{
    if (url.scheme().isEmpty() && url.path().isEmpty() && url.hasFragment()) {
        showSection(url.fragment());
        return;
    }
    QDesktopServices::openUrl(url);
}

void HelpDock::showContextMenu(const QPoint &pos)
{
    QMenu *menu = m_browser->createStandardContextMenu(pos);
    const QString example = exampleAt(m_browser->cursorForPosition(pos).position());
    if (!example.isEmpty()) {
        menu->addSeparator();
        menu->addAction(tr("&Insert Example into Editor"), this,
                        [this, example] { emit insertExample(example); });
        menu->addAction(tr("Copy &Example"), this,
                        [example] { QApplication::clipboard()->setText(example); });
    }
    menu->setAttribute(Qt::WA_DeleteOnClose);
    menu->popup(m_browser->viewport()->mapToGlobal(pos));
}

} // namespace mpml3d::editor
