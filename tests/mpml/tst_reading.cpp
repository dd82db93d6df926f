// The three ways into the parser give one document: a file (decoded as it is read, the
// reader reading the text encoded back as it goes), its bytes, and its decoded text (the
// editor's way; a large text is also encoded as the reader goes). Checked on the kinds
// of files where the ways could part: characters of two, three and four bytes at every
// place around the reading's chunk boundaries and the encoder's buffers, byte order
// marks, UTF-16, invalid and cut-off UTF-8, other declared encodings, tiny and empty
// files, a start tag with too many attributes, and files above the size limit. And the
// strings a document's parsed scripts own live as long as the document.
#include "mpml/parser.h"
#include "mpml/validator.h"

#include <QFile>
#include <QStringDecoder>
#include <QTemporaryDir>
#include <QtTest>

using namespace mpml3d;

Q_DECLARE_METATYPE(QByteArray)

namespace {

/// What a user sees of a document: its elements with their places and texts, whether it
/// is well-formed, and the diagnostics of parsing and validating it.
QString summary(const Document &doc)
{
    QString out =
        QStringLiteral("wellFormed=%1 elements=%2\n").arg(doc.wellFormed).arg(doc.elements.size());
    for (const Element &e : doc.elements) {
        out += QStringLiteral("%1 %2 [%3,%4) start [%5,%6) end [%7,%8) text '%9'")
                   .arg(e.name)
                   .arg(e.parent)
                   .arg(e.span.begin)
                   .arg(e.span.end)
                   .arg(e.startTag.begin)
                   .arg(e.startTag.end)
                   .arg(e.endTag.begin)
                   .arg(e.endTag.end)
                   .arg(e.text);
        for (const Attribute &a : e.attributes)
            out += QStringLiteral(" %1='%2'@%3").arg(a.name, a.value).arg(a.valueSpan.begin);
        out += QStringLiteral(" command=%1\n").arg(e.command != nullptr);
    }
    out += formatDiagnosticsText(QStringLiteral("f.mpml3d"), Validator().validate(doc));
    return out;
}

/// A script of about `bytes` bytes whose texts and attribute values hold `special`
/// (a character of several bytes) again and again, shifted by `shift` ASCII characters,
/// so that a multi-byte character straddles every kind of boundary somewhere.
QByteArray scriptOf(qsizetype bytes, const QString &special, int shift)
{
    QString s =
        QStringLiteral("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MPML3D version=\"1.0\">\n"
                       "<Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                       "</Entities></Head>\n<Body>\n");
    s += QString(shift, u'x');
    for (int i = 0; s.size() < bytes / 2; ++i)
        s += QStringLiteral("<Task name=\"t%1\" weight=\"%2\"><Action> yuki.speak(\"%2%2 &amp; "
                            "%2\") </Action></Task>\n%2")
                 .arg(i)
                 .arg(special.repeated(1 + i % 7));
    s += QStringLiteral("</Body>\n</MPML3D>\n");
    return s.toUtf8();
}

} // namespace

class TestReading : public QObject
{
    Q_OBJECT

private slots:
    void threeWaysAgree_data();
    void threeWaysAgree();
    void fileAboveTheLimit();
    void escapedStringsLiveWithTheDocument();
};

void TestReading::threeWaysAgree_data()
{
    QTest::addColumn<QByteArray>("bytes");
    const QList<std::pair<const char *, QString>> specials{
        {"two bytes", QStringLiteral("é")},
        {"three bytes", QStringLiteral("日本")},
        {"four bytes", QString::fromUcs4(U"\U0001F600")},
        {"mixed", QString::fromUcs4(U"é日\U0001F600")}};
    for (const auto &[name, special] : specials)
        for (int shift = 0; shift < 4; ++shift)
            QTest::addRow("%s, shift %d", name, shift) << scriptOf(300 * 1000, special, shift);
    const QByteArray large = scriptOf(200 * 1000, QStringLiteral("日"), 0);
    QTest::addRow("byte order mark") << "\xEF\xBB\xBF" + large;
    QTest::addRow("two byte order marks") << "\xEF\xBB\xBF\xEF\xBB\xBF" + large;
    QTest::addRow("UTF-16") << "\xFF\xFE" + large;
    QByteArray invalid = large;
    const qsizetype past = large.size() * 3 / 4; // past the first 64 KiB chunk
    Q_ASSERT(past > 64 * 1024);
    invalid[past] = char(0xFF);
    QTest::addRow("invalid UTF-8 past the first chunk") << invalid;
    for (const char *cut : {"\xE6", "\xE6\x97", "\xF0\x9F\x98", "\xC3"})
        QTest::addRow("ends inside a character: %s", QByteArray(cut).toHex(' ').constData())
            << large + cut;
    QTest::addRow("ends in a stray continuation byte") << large + "\x80";
    QByteArray latin1 = large;
    latin1.replace("encoding=\"UTF-8\"", "encoding=\"ISO-8859-1\"");
    QTest::addRow("declares ISO-8859-1") << latin1;
    QTest::addRow("chunk-sized") << large.left(64 * 1024);
    QTest::addRow("tiny") << QByteArray("<MPML3D/>");
    QTest::addRow("empty") << QByteArray();
    QTest::addRow("not XML") << QByteArray(100000, 'a');
    QByteArray flood = large;
    QByteArray attributes;
    for (int i = 0; i < 2000; ++i)
        attributes += " a" + QByteArray::number(i) + "=\"\xE6\x97\xA5\"";
    flood.replace("<Body>", "<Body" + attributes + ">");
    QTest::addRow("too many attributes") << flood;
}

void TestReading::threeWaysAgree()
{
    QFETCH(QByteArray, bytes);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("f.mpml3d"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    QCOMPARE(f.write(bytes), bytes.size());
    f.close();
    const Parser parser;
    const auto fromBytes = parser.parse(bytes, path);
    const auto fromFile = parser.parseFile(path);
    QCOMPARE(fromFile->text, fromBytes->text);
    const QString expected = summary(*fromBytes);
    QCOMPARE(summary(*fromFile), expected);
    // The editor's way: the text decoded as the editor decodes it, where it decodes.
    QByteArrayView body(bytes);
    if (body.startsWith("\xEF\xBB\xBF")) body = body.sliced(3);
    QStringDecoder decoder(QStringDecoder::Utf8, QStringDecoder::Flag::Stateless);
    const QString decoded = decoder(body);
    if (decoder.hasError() || body.startsWith("\xFF\xFE")) return;
    QCOMPARE(summary(*parser.parseText(decoded, path)), expected);
}

void TestReading::fileAboveTheLimit()
{
    // A file one byte above the limit is refused; one at the limit is read whole.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    ParseLimits limits;
    limits.maxBytes = 100 * 1000;
    const Parser parser(lang::Registry::builtin(), limits);
    const QByteArray at = scriptOf(limits.maxBytes, QStringLiteral("e"), 0).left(limits.maxBytes);
    for (const QByteArray &bytes : {at, at + 'x'}) {
        const QString path = dir.filePath(QStringLiteral("f%1.mpml3d").arg(bytes.size()));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        QCOMPARE(f.write(bytes), bytes.size());
        f.close();
        const auto doc = parser.parseFile(path);
        const bool refused = !doc->diagnostics.isEmpty() &&
                             doc->diagnostics.first().code == QStringLiteral("too-large");
        QCOMPARE(refused, bytes.size() > limits.maxBytes);
        if (!refused) QCOMPARE(doc->text.toUtf8(), bytes);
    }
}

void TestReading::escapedStringsLiveWithTheDocument()
{
    // Strings with escapes are the only parsed values that own their text; they stay
    // readable as long as the document, in commands, triggers and conditions alike, for
    // every document of many (each freed before the next is parsed).
    const QString text = QStringLiteral(
        "<MPML3D version=\"1.0\">\n<Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
        "<Entity type=\"user\" name=\"user\"/></Entities></Head>\n<Body startImmediately=\"t\">\n"
        "<Perception name=\"p\" condition=\"user.saysWord == &quot;a\\&quot;%1&quot;\">"
        " onEvent(user, \"saysWord\", \"w\\\\%1\") </Perception>\n"
        "<Task name=\"t\"><Action> yuki.speak(\"a \\\"%1\\\" word\") </Action></Task>\n"
        "</Body>\n</MPML3D>\n");
    for (int i = 0; i < 50; ++i) {
        const QString n = QString::number(i);
        const auto doc = Parser().parseText(text.arg(n), QStringLiteral("e.mpml3d"));
        QVERIFY2(
            !hasErrors(Validator().validate(*doc)),
            qPrintable(formatDiagnosticsText(QStringLiteral("e"), Validator().validate(*doc))));
        const Element *action = nullptr, *perception = nullptr;
        for (const Element &e : doc->elements) {
            if (e.command) action = &e;
            if (e.trigger) perception = &e;
        }
        QVERIFY(action && perception);
        QCOMPARE(action->command->args.at(0).value.text,
                 QStringLiteral("a \"") + n + QStringLiteral("\" word"));
        QCOMPARE(perception->trigger->value.text, QStringLiteral("w\\") + n);
        const Attribute *condition = perception->attribute(u"condition");
        QVERIFY(condition && condition->condition);
        const script::Expr &literal =
            condition->condition->node(condition->condition->rootNode().rhs);
        QCOMPARE(literal.literal.text, QStringLiteral("a\"") + n);
    }
}

QTEST_GUILESS_MAIN(TestReading)
#include "tst_reading.moc"
