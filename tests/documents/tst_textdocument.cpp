#include "documents/textdocument.h"

#include <QSignalSpy>
#include <QTest>

using mpml3d::studio::TextDocument;

class TestTextDocument : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void replaceUndoRedo();
    void signalsCarryTheRange();
    void typingMergesWithinAWord_data();
    void typingMergesWithinAWord();
    void backspaceAndDeleteMerge();
    void replacementsDoNotMerge();
    void noMergeAcrossTheCleanState();
    void resetClearsTheHistory();
    void staleRangesAreClipped();
    void applyPushesNothing();
};

void TestTextDocument::replaceUndoRedo()
{
    TextDocument doc;
    doc.resetText(QStringLiteral("hello world"));
    doc.replace(6, 5, QStringLiteral("there"));
    QCOMPARE(doc.text(), QStringLiteral("hello there"));
    doc.replace(0, 0, QStringLiteral("oh, "));
    QCOMPARE(doc.text(), QStringLiteral("oh, hello there"));
    QCOMPARE(doc.undoStack()->count(), 2);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("hello there"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("hello world"));
    QVERIFY(!doc.undoStack()->canUndo());
    doc.undoStack()->redo();
    doc.undoStack()->redo();
    QCOMPARE(doc.text(), QStringLiteral("oh, hello there"));
    // Non-BMP text: positions are UTF-16 code units.
    doc.replace(0, 0, QStringLiteral("\U0001F600"));
    QCOMPARE(doc.text().size(), qsizetype(17));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("oh, hello there"));
}

void TestTextDocument::signalsCarryTheRange()
{
    TextDocument doc;
    doc.resetText(QStringLiteral("abcdef"));
    QSignalSpy spy(&doc, &TextDocument::contentsChanged);
    doc.replace(1, 2, QStringLiteral("XYZW"));
    QCOMPARE(spy.size(), 1);
    QCOMPARE(spy.at(0).at(0).value<qsizetype>(), qsizetype(1));
    QCOMPARE(spy.at(0).at(1).value<qsizetype>(), qsizetype(2));
    QCOMPARE(spy.at(0).at(2).value<qsizetype>(), qsizetype(4));
    doc.undoStack()->undo(); // puts "bc" back where "XYZW" is
    QCOMPARE(spy.size(), 2);
    QCOMPARE(spy.at(1).at(0).value<qsizetype>(), qsizetype(1));
    QCOMPARE(spy.at(1).at(1).value<qsizetype>(), qsizetype(4));
    QCOMPARE(spy.at(1).at(2).value<qsizetype>(), qsizetype(2));
    doc.undoStack()->redo();
    QCOMPARE(spy.size(), 3);
    QCOMPARE(spy.at(2).at(1).value<qsizetype>(), qsizetype(2));
    QCOMPARE(spy.at(2).at(2).value<qsizetype>(), qsizetype(4));

    // A mirror that applies every signal to its own copy stays equal to the text.
    QString mirror = doc.text();
    connect(&doc, &TextDocument::contentsChanged, this,
            [&](qsizetype position, qsizetype removed, qsizetype added) {
                mirror.replace(position, removed, doc.text().mid(position, added));
            });
    doc.replace(0, 0, QStringLiteral("q"));
    doc.replace(1, 0, QStringLiteral("r"));
    doc.replace(3, 3, QString());
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    doc.undoStack()->redo();
    QCOMPARE(mirror, doc.text());
}

void TestTextDocument::typingMergesWithinAWord_data()
{
    QTest::addColumn<QString>("typed");
    QTest::addColumn<QStringList>("undoSteps"); // the text after each undo

    QTest::newRow("one word") << QStringLiteral("hello") << QStringList{QString()};
    QTest::newRow("two words") << QStringLiteral("ab cd")
                               << QStringList{QStringLiteral("ab "), QStringLiteral("ab"),
                                              QString()};
    QTest::newRow("digits and underscore")
        << QStringLiteral("x_1 2")
        << QStringList{QStringLiteral("x_1 "), QStringLiteral("x_1"), QString()};
    QTest::newRow("markup") << QStringLiteral("<a>")
                            << QStringList{QStringLiteral("<a"), QStringLiteral("<"), QString()};
    QTest::newRow("non-ASCII letters") << QStringLiteral("größe") << QStringList{QString()};
}

void TestTextDocument::typingMergesWithinAWord()
{
    QFETCH(QString, typed);
    QFETCH(QStringList, undoSteps);
    TextDocument doc;
    for (qsizetype i = 0; i < typed.size(); ++i)
        doc.replace(i, 0, typed.mid(i, 1));
    QCOMPARE(doc.text(), typed);
    QCOMPARE(doc.undoStack()->count(), undoSteps.size());
    for (const QString &after : undoSteps) {
        doc.undoStack()->undo();
        QCOMPARE(doc.text(), after);
    }
    for (int i = 0; i < undoSteps.size(); ++i)
        doc.undoStack()->redo();
    QCOMPARE(doc.text(), typed);
}

void TestTextDocument::backspaceAndDeleteMerge()
{
    TextDocument doc;
    doc.resetText(QStringLiteral("one two three"));
    for (qsizetype at = 7; at > 4; --at) // backspace over "two"
        doc.replace(at - 1, 1, QString());
    QCOMPARE(doc.text(), QStringLiteral("one  three"));
    QCOMPARE(doc.undoStack()->count(), 1);
    for (int i = 0; i < 5; ++i) // delete key over "three" at the same place
        doc.replace(5, 1, QString());
    QCOMPARE(doc.text(), QStringLiteral("one  "));
    QCOMPARE(doc.undoStack()->count(), 2);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("one  three"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("one two three"));
    // A backspace over a space is a step of its own.
    doc.replace(3, 1, QString());
    doc.replace(2, 1, QString());
    QCOMPARE(doc.undoStack()->count(), 2);
}

void TestTextDocument::replacementsDoNotMerge()
{
    TextDocument doc;
    doc.replace(0, 0, QStringLiteral("ab")); // a paste
    doc.replace(2, 0, QStringLiteral("c"));  // typing after it: a step of its own
    doc.replace(3, 0, QStringLiteral("d"));  // merges with "c"
    QCOMPARE(doc.undoStack()->count(), 2);
    doc.replace(0, 1, QStringLiteral("X")); // overwrite: a replacement
    doc.replace(1, 0, QStringLiteral("y")); // typing after a replacement
    QCOMPARE(doc.text(), QStringLiteral("Xybcd"));
    QCOMPARE(doc.undoStack()->count(), 4);
    doc.replace(4, 0, QStringLiteral("q")); // not where the last typing ended
    QCOMPARE(doc.text(), QStringLiteral("Xybcqd"));
    QCOMPARE(doc.undoStack()->count(), 5);
    doc.replace(1, 1, QStringLiteral("y")); // changes nothing
    QCOMPARE(doc.undoStack()->count(), 5);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("Xybcd"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("Xbcd"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("abcd"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("ab"));
}

void TestTextDocument::noMergeAcrossTheCleanState()
{
    TextDocument doc;
    doc.replace(0, 0, QStringLiteral("a"));
    doc.undoStack()->setClean(); // saved
    doc.replace(1, 0, QStringLiteral("b"));
    QCOMPARE(doc.undoStack()->count(), 2);
    doc.undoStack()->undo();
    QVERIFY(doc.undoStack()->isClean());
    QCOMPARE(doc.text(), QStringLiteral("a"));
}

void TestTextDocument::resetClearsTheHistory()
{
    TextDocument doc;
    doc.replace(0, 0, QStringLiteral("draft"));
    QSignalSpy changed(&doc, &TextDocument::contentsChanged);
    QSignalSpy reset(&doc, &TextDocument::reset);
    doc.resetText(QStringLiteral("from disk"));
    QCOMPARE(doc.text(), QStringLiteral("from disk"));
    QCOMPARE(reset.size(), 1);
    QCOMPARE(changed.size(), 0);
    QCOMPARE(doc.undoStack()->count(), 0);
    QVERIFY(!doc.undoStack()->canUndo());
}

void TestTextDocument::staleRangesAreClipped()
{
    TextDocument doc;
    doc.resetText(QStringLiteral("abc"));
    QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("clipped")));
    doc.replace(2, 10, QStringLiteral("Z"));
    QCOMPARE(doc.text(), QStringLiteral("abZ"));
    QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("clipped")));
    doc.replace(99, 1, QStringLiteral("!"));
    QCOMPARE(doc.text(), QStringLiteral("abZ!"));
    QTest::ignoreMessage(QtWarningMsg, QRegularExpression(QStringLiteral("clipped")));
    doc.replace(-5, 1, QString());
    QCOMPARE(doc.text(), QStringLiteral("bZ!"));
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), QStringLiteral("abc"));
}

void TestTextDocument::applyPushesNothing()
{
    TextDocument doc;
    doc.resetText(QStringLiteral("abc"));
    QSignalSpy spy(&doc, &TextDocument::contentsChanged);
    doc.apply(1, 1, QStringLiteral("BB"));
    QCOMPARE(doc.text(), QStringLiteral("aBBc"));
    QCOMPARE(doc.undoStack()->count(), 0);
    QCOMPARE(spy.size(), 1);
    doc.apply(2, 0, QString()); // nothing
    QCOMPARE(spy.size(), 1);
}

QTEST_GUILESS_MAIN(TestTextDocument)
#include "tst_textdocument.moc"
