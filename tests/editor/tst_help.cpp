// Help inside the IDE (issue 23): F1 shows the reference's section of the element,
// attribute, command or state at the cursor; the reference's links, search and examples;
// Help > Examples, File > New from Template and the About box.
#include "editor/help/helpcontroller.h"
#include "editor/help/helpdock.h"
#include "editor/help/helptopic.h"
#include "editor/help/templates.h"
#include "editor/mainwindow.h"
#include "editor/scripteditor.h"
#include "formats/catalogcheck.h"
#include "mpml/datadirs.h"
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "waits.h"

#include <QAbstractTextDocumentLayout>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QScrollBar>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextDocument>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;
using mpml3d::test::kEventTimeoutMs;

namespace {

QString readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

QString referencePath()
{
    return DataDirs::path(DataDirs::Kind::Documentation) + QStringLiteral("/language-reference.md");
}

/// The headings of the reference's Markdown at `level` (3: "### Task"), their text without
/// the backticks.
QStringList headings(int level)
{
    QStringList out;
    const QRegularExpression re(QStringLiteral("^%1 (.+)$").arg(QString(level, u'#')),
                                QRegularExpression::MultilineOption);
    for (auto it = re.globalMatch(readAll(referencePath())); it.hasNext();)
        out << it.next().captured(1).remove(u'`');
    return out;
}

/// The reference's elements (the "### X" headings between "## Elements" and the next "##").
QStringList elements()
{
    const QString md = readAll(referencePath());
    const qsizetype from = md.indexOf(QStringLiteral("\n## Elements\n"));
    const qsizetype to = md.indexOf(QStringLiteral("\n## "), from + 1);
    QStringList out;
    const QRegularExpression re(QStringLiteral("^### (\\w+)$"),
                                QRegularExpression::MultilineOption);
    for (auto it = re.globalMatch(md.mid(from, to - from)); it.hasNext();)
        out << it.next().captured(1);
    return out;
}

/// Whether the heading of `anchor` is at the top of the help view (or, for a section near
/// the end, the view scrolled as far as it goes with the heading in it).
bool headingAtTop(HelpDock *dock, const QString &anchor)
{
    QTextBrowser *b = dock->browser();
    for (QTextBlock block = b->document()->begin(); block.isValid(); block = block.next()) {
        if (block.blockFormat().headingLevel() == 0 || headingAnchor(block.text()) != anchor)
            continue;
        const int top = int(b->document()->documentLayout()->blockBoundingRect(block).top());
        QScrollBar *bar = b->verticalScrollBar();
        return bar->value() == top || (bar->value() == bar->maximum() && top >= bar->value() &&
                                       top < bar->value() + b->viewport()->height());
    }
    return false;
}

} // namespace

class TestHelp : public QObject
{
    Q_OBJECT

    QTemporaryDir m_dir;
    std::unique_ptr<MainWindow> m_window;
    HelpDock *m_dock = nullptr;
    ScriptEditor *m_editor = nullptr;

    /// F1 with the cursor at the first `marker` ('|') in `text`, in the editor.
    void f1At(QString text)
    {
        const qsizetype at = text.indexOf(u'|');
        text.remove(at, 1);
        m_editor->document()->resetText(text);
        m_editor->goToOffset(text.left(at).toUtf8().size());
        m_window->findChild<QAction *>(QStringLiteral("helpReference"))->trigger();
    }

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setApplicationVersion(QStringLiteral("9.8.7"));
        m_window = std::make_unique<MainWindow>(m_dir.filePath(QStringLiteral("recovery")));
        m_window->resize(1400, 900);
        m_window->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
        m_editor = m_window->newDocument();
        m_dock = m_window->findChild<HelpDock *>();
        QVERIFY(m_dock);
        QVERIFY(!m_dock->isVisible());
    }

    void cleanupTestCase()
    {
        for (int i = 0; i < m_window->documentCount(); ++i) {
            m_window->editorAt(i)->discardRecovery();
            m_window->editorAt(i)->setModified(false);
        }
        m_window.reset();
    }

    void topics_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<int>("kind");
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("element");
        using K = HelpTopic::Kind;
        QTest::newRow("element") << "<Ta|sk name=\"t\">" << int(K::Element) << "Task"
                                 << "";
        QTest::newRow("end tag") << "</Sequ|ential>" << int(K::Element) << "Sequential"
                                 << "";
        QTest::newRow("attribute") << "<Task pri|ority=\"1\">" << int(K::Attribute) << "priority"
                                   << "Task";
        QTest::newRow("attribute before =")
            << "<Task priority| = \"1\">" << int(K::Attribute) << "priority"
            << "Task";
        QTest::newRow("value") << "<Task manager=\"ke|n\">" << int(K::Word) << "ken"
                               << "";
        QTest::newRow("command") << "<Action> ken.spe|ak(\"hi\") </Action>" << int(K::Command)
                                 << "speak"
                                 << "ken";
        QTest::newRow("command in attribute")
            << "<Task startOn=\"x\"> scene.start|Task(\"t\")" << int(K::Command) << "startTask"
            << "scene";
        QTest::newRow("state") << "condition=\"user.atten|tion &lt; 0.3\"" << int(K::Word)
                               << "attention"
                               << "";
        QTest::newRow("nothing") << "<Task>  |  </Task>" << int(K::None) << ""
                                 << "";
    }

    void topics()
    {
        QFETCH(QString, text);
        QFETCH(int, kind);
        QFETCH(QString, name);
        QFETCH(QString, element);
        const qsizetype at = text.indexOf(u'|');
        text.remove(at, 1);
        const HelpTopic t = helpTopicAt(text, at);
        QCOMPARE(int(t.kind), kind);
        QCOMPARE(t.name, name);
        QCOMPARE(t.element, element);
    }

    // Every element of the reference: F1 on its start tag shows its section at the top.
    void f1OnElement_data()
    {
        QTest::addColumn<QString>("element");
        const QStringList all = elements();
        QVERIFY(all.size() >= 10);
        for (const QString &e : all)
            QTest::newRow(qPrintable(e)) << e;
    }

    void f1OnElement()
    {
        QFETCH(QString, element);
        f1At(QStringLiteral("<MPML3D>\n  <%1| />\n</MPML3D>\n").arg(element));
        QTRY_VERIFY_WITH_TIMEOUT(m_dock->isVisible(), kEventTimeoutMs);
        QCOMPARE(m_dock->currentSection(), headingAnchor(element));
        QVERIFY2(headingAtTop(m_dock, headingAnchor(element)), qPrintable(element));
    }

    // Every command of every entity type: F1 on `type.command(` shows its section.
    void f1OnCommand_data()
    {
        QTest::addColumn<QString>("heading");
        for (const QString &h : headings(4))
            if (h.contains(u'.') && h.contains(u'(')) QTest::newRow(qPrintable(h)) << h;
    }

    void f1OnCommand()
    {
        QFETCH(QString, heading);
        const QString call = heading.left(heading.indexOf(u'('));
        const qsizetype dot = call.indexOf(u'.');
        f1At(QStringLiteral("<Action> %1.%2|() </Action>").arg(call.left(dot), call.mid(dot + 1)));
        QTRY_VERIFY_WITH_TIMEOUT(m_dock->isVisible(), kEventTimeoutMs);
        QCOMPARE(m_dock->currentSection(), headingAnchor(heading));
        QVERIFY(headingAtTop(m_dock, headingAnchor(heading)));
    }

    // An attribute: its element's section, with the attribute's row selected; a state: the
    // section of the entity type that has it, its row selected.
    void f1OnAttributeAndState()
    {
        f1At(QStringLiteral("<Task prio|rity=\"1\"/>"));
        QCOMPARE(m_dock->currentSection(), QStringLiteral("task"));
        QCOMPARE(m_dock->browser()->textCursor().selectedText(), QStringLiteral("priority"));
        f1At(QStringLiteral("<Perception condition=\"ken.says|Word == 'hi'\"/>"));
        QCOMPARE(m_dock->currentSection(), QStringLiteral("entity-type-human"));
        QCOMPARE(m_dock->browser()->textCursor().selectedText(), QStringLiteral("saysWord"));
        // Something the reference does not have leaves the view where it was.
        f1At(QStringLiteral("<Nonexist|entElement/>"));
        QCOMPARE(m_dock->currentSection(), QStringLiteral("entity-type-human"));
    }

    // Every link inside the reference leads to a section of it.
    void linksWork()
    {
        QTextDocument *doc = m_dock->browser()->document();
        int links = 0;
        for (QTextBlock b = doc->begin(); b.isValid(); b = b.next())
            for (auto it = b.begin(); !it.atEnd(); ++it) {
                const QString href = it.fragment().charFormat().anchorHref();
                if (!href.startsWith(u'#')) continue;
                ++links;
                emit m_dock->browser()->anchorClicked(QUrl(href));
                QVERIFY2(m_dock->currentSection() == href.mid(1), qPrintable(href));
                QVERIFY2(headingAtTop(m_dock, href.mid(1)), qPrintable(href));
            }
        QVERIFY(links > 30);
    }

    void search()
    {
        QLineEdit *field = m_dock->searchField();
        field->setFocus();
        field->clear();
        QTest::keyClicks(field, QStringLiteral("preempt"));
        QCOMPARE(m_dock->browser()->textCursor().selectedText().toLower(),
                 QStringLiteral("preempt"));
        const int first = m_dock->browser()->textCursor().position();
        QTest::keyClick(field, Qt::Key_Return); // the next one
        QVERIFY(m_dock->browser()->textCursor().position() != first);
        QVERIFY(!m_dock->find(QStringLiteral("zqxjkvw")));
    }

    // The examples of the reference (its ```xml blocks) are whole, and go into the editor.
    void examplesIntoEditor()
    {
        const QString md = readAll(referencePath());
        const qsizetype fence = md.indexOf(QStringLiteral("```xml\n<Task"));
        QVERIFY(fence >= 0);
        const QString expected =
            md.mid(fence + 7, md.indexOf(QStringLiteral("```"), fence + 7) - fence - 7);
        QTextDocument *doc = m_dock->browser()->document();
        const QTextCursor at = doc->find(expected.section(u'\n', 0, 0));
        QVERIFY(!at.isNull());
        QCOMPARE(m_dock->exampleAt(at.position()), expected);
        QCOMPARE(m_dock->exampleAt(0), QString()); // the title is no example
        m_editor->document()->resetText(QStringLiteral("<Body>\n\n</Body>\n"));
        m_editor->goToOffset(7);
        emit m_dock->insertExample(expected);
        QCOMPARE(m_editor->document()->text(),
                 QStringLiteral("<Body>\n") + expected + QStringLiteral("\n</Body>\n"));
    }

    // The presentation templates check without errors; the catalog is a catalog; each
    // opens from File > New from Template.
    void templates()
    {
        const ResourceLocator resources;
        for (const DocumentTemplate &t : documentTemplates()) {
            if (formats::isCatalogXml(t.text.toUtf8())) continue;
            ValidatorOptions options;
            options.resources = &resources;
            const CheckResult r = Validator().check(Parser().parseText(t.text, t.title), options);
            QVERIFY2(!hasErrors(r.diagnostics),
                     qPrintable(formatDiagnosticsText(t.title, r.diagnostics)));
        }
        QVERIFY(formats::isCatalogXml(documentTemplates().back().text.toUtf8()));
        auto *menu = m_window->findChild<QMenu *>(QStringLiteral("templates"));
        QVERIFY(menu);
        QCOMPARE(menu->actions().size(), documentTemplates().size());
        const int before = m_window->documentCount();
        menu->actions().at(1)->trigger();
        QCOMPARE(m_window->documentCount(), before + 1);
        QCOMPARE(m_window->currentEditor()->document()->text(), documentTemplates().at(1).text);
        QVERIFY(m_window->currentEditor()->path().isEmpty()); // untitled: Save asks where
        m_editor = m_window->currentEditor();
    }

    // Help > Examples lists the shipped examples and opens them as the user's copies.
    void examplesMenu()
    {
        auto *menu = m_window->findChild<QMenu *>(QStringLiteral("examples"));
        QVERIFY(menu);
        emit menu->aboutToShow();
        const QStringList shipped = QDir(DataDirs::path(DataDirs::Kind::Examples))
                                        .entryList({QStringLiteral("*.mpml3d")}, QDir::Files);
        QCOMPARE(menu->actions().size(), shipped.size());
        menu->actions().front()->trigger();
        const QString path = m_window->currentEditor()->path();
        QCOMPARE(QFileInfo(path).fileName(), shipped.front());
        QVERIFY2(!path.startsWith(DataDirs::path(DataDirs::Kind::Examples)), qPrintable(path));
        m_editor = m_window->currentEditor();
    }

    void about()
    {
        const QString text = HelpController::aboutText();
        QVERIFY(text.contains(QStringLiteral("MPML3D Studio 9.8.7")));
        QVERIFY(text.contains(QStringLiteral("GPL-3.0-or-later")));
        QVERIFY(text.contains(QString::fromLatin1(qVersion())));
        QVERIFY(text.contains(QStringLiteral("QScintilla")));
    }

    // A picture to look at: F1 on <Task, the help dock beside the editor.
    void screenshot()
    {
        f1At(QStringLiteral("<MPML3D>\n  <Body>\n    <Ta|sk name=\"t\"/>\n  </Body>\n</MPML3D>\n"));
        QTRY_VERIFY_WITH_TIMEOUT(headingAtTop(m_dock, QStringLiteral("task")), kEventTimeoutMs);
        const QString path = QStringLiteral(MPML3D_BUILD_DIR "/help-f1-task.png");
        QVERIFY(m_window->grab().save(path));
        qInfo("screenshot: %s", qPrintable(path));
    }
};

QTEST_MAIN(TestHelp)
#include "tst_help.moc"
