// Scripts are read from their UTF-8 bytes (a file) or from decoded text (the editor), on
// the caller's thread alone. An author must get the very same document and diagnostics
// either way: every range, every decoded text, every parsed command, every message.
// These tests parse each input both ways and compare everything the document holds, and
// check that parsing and validating leave the other cores alone.
#include "mpml/largeblocks.h"
#include "mpml/parser.h"
#include "mpml/validator.h"

#include <QDir>
#include <QFile>
#include <QtTest>

#include <ctime>

using namespace mpml3d;

namespace {

QString sourcePath(const QString &rel)
{
    return QStringLiteral(MPML3D_SOURCE_DIR "/") + rel;
}

QString span(script::Span s)
{
    return QStringLiteral("[%1,%2)").arg(s.begin).arg(s.end);
}

QString value(const script::Value &v)
{
    return QStringLiteral("%1:%2:%3%4")
        .arg(int(v.kind))
        .arg(v.text)
        .arg(v.number)
        .arg(span(v.span));
}

/// Everything a Document holds, as text.
QString dump(const Document &doc)
{
    QString out;
    QTextStream s(&out);
    s << "wellFormed " << doc.wellFormed << " elements " << doc.elements.size() << '\n';
    for (const Element &e : doc.elements) {
        s << e.name << " parent " << e.parent << " depth " << e.depth << ' ' << span(e.span)
          << span(e.startTag) << span(e.nameSpan) << span(e.endTag) << " children";
        for (int c : e.children)
            s << ' ' << c;
        s << "\n  text '" << e.text << "' runs";
        for (const TextSegment &t : e.textSegments)
            s << ' ' << t.decodedBegin << span(t.raw) << t.verbatim;
        s << '\n';
        for (const Attribute &a : e.attributes) {
            s << "  @" << a.name << "='" << a.value << "' " << span(a.nameSpan) << span(a.valueSpan)
              << (a.spec ? " known" : " unknown");
            if (a.eventRefs)
                for (const script::EventRef &r : *a.eventRefs)
                    s << " ref " << r.name << span(r.nameSpan) << r.index << span(r.indexSpan)
                      << int(r.point) << span(r.pointSpan) << span(r.span);
            if (a.names)
                for (const auto &[n, sp] : *a.names)
                    s << " name " << n << span(sp);
            if (a.condition) {
                s << " condition root " << a.condition->root;
                for (const script::Expr &x : a.condition->nodes)
                    s << " (" << int(x.op) << ' ' << value(x.literal) << ' ' << x.entity
                      << span(x.entitySpan) << x.state << span(x.stateSpan) << ' ' << x.lhs << ' '
                      << x.rhs << span(x.span) << ')';
            }
            s << '\n';
        }
        if (const script::Command *c = e.command) {
            s << "  command " << c->entity << span(c->entitySpan) << c->name << span(c->nameSpan)
              << span(c->argsSpan) << span(c->span);
            for (const script::Argument &a : c->args)
                s << " (" << a.name << span(a.nameSpan) << ' ' << value(a.value) << span(a.span)
                  << ')';
            s << '\n';
        }
        if (const script::Trigger *t = e.trigger)
            s << "  trigger " << int(t->kind) << span(t->functionSpan) << ' ' << value(t->entity)
              << ' ' << value(t->state) << ' ' << value(t->value) << span(t->span) << '\n';
    }
    s << formatDiagnosticsText(doc.fileName, doc.diagnostics);
    return out;
}

std::shared_ptr<const Document> parse(const QByteArray &bytes)
{
    return Parser().parse(bytes, QStringLiteral("p.mpml3d"));
}

/// The same bytes as the editor hands them over: decoded (without a byte order mark).
std::shared_ptr<const Document> parseAsText(const QByteArray &bytes)
{
    QByteArrayView body(bytes);
    if (body.startsWith("\xEF\xBB\xBF")) body = body.sliced(3);
    return Parser().parseText(QString::fromUtf8(body), QStringLiteral("p.mpml3d"));
}

/// Fails with the first difference of two dumps rather than megabytes of them.
void compareDumps(const QString &a, const QString &b, const char *what)
{
    if (a == b) return;
    qsizetype i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i])
        ++i;
    QFAIL(qPrintable(QStringLiteral("documents differ at %1:\nfirst: %2\n%3: %4")
                         .arg(i)
                         .arg(a.mid(std::max<qsizetype>(0, i - 80), 200), QLatin1String(what),
                              b.mid(std::max<qsizetype>(0, i - 80), 200))));
}

/// A presentation of about `bytes` bytes with a bit of everything the reader reports:
/// entities, CDATA, comments, processing instructions, unknown elements and attributes,
/// syntax errors in commands and conditions, and (`crlf`) Windows line ends.
QByteArray generate(qsizetype bytes, bool crlf)
{
    QString s = QStringLiteral(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MPML3D version=\"1.0\">\n<Head>\n"
        "<Title>Gen &amp; more</Title>\n<Entities>\n"
        "<Entity type=\"human\" name=\"yuki\">\n"
        "<StateParameter name=\"arousal\" type=\"float\" value=\"0.3\"/>\n</Entity>\n"
        "<Entity type=\"user\" name=\"user\"/>\n</Entities>\n</Head>\n"
        "<Body startImmediately=\"t0\">\n");
    for (int t = 0; s.size() < bytes; ++t) {
        s += QStringLiteral(
                 "<!-- task %1 -->\n<?note %1?>\n"
                 "<Perception name=\"p%1\" condition=\"yuki.arousal &gt; 0.%2 and "
                 "user.attention &lt; 0.3\"> onEvent(user, \"saysWord\", \"w%1\") </Perception>\n"
                 "<Task name=\"t%1\" priority=\"%2\" startOn=\"p%1\" colour=\"blue\">\n"
                 "<Sequential>\n"
                 "<Action name=\"q%1\"> yuki.speak(\"Caf\u00e9 number %1 &#233;t\u00e9 "
                 "&lt;now&gt;\") "
                 "</Action>\n"
                 "<Action startOn=\"q%1[2].end\"><![CDATA[ yuki.gaze(user) ]]></Action>\n"
                 "<Action> yuki.gesture(\"beat\", speed=%3) </Action>\n"
                 "<Action> yuki.speak(\u201cquoted\u201d) </Action>\n"
                 "<Gesture name=\"g%1\">unknown</Gesture>\n"
                 "<Action condition=\"yuki.arousal &gt;\"> yuki.wait(1) </Action>\n"
                 "</Sequential>\n</Task>\n")
                 .arg(t)
                 .arg(t % 9)
                 .arg(t % 3 == 0 ? QStringLiteral("0.5") : QStringLiteral("fast"));
    }
    s += QStringLiteral("</Body>\n</MPML3D>\n");
    if (crlf) s.replace(u'\n', QStringLiteral("\r\n"));
    return s.toUtf8();
}

} // namespace

class TestPipeline : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void sameDocument_data();
    void sameDocument();
    void sameDiagnosticsAfterValidation();
    void largeBlocksComeBack();
    void invalidUtf8();
    void parsesOnTheCallersThread();
};

void TestPipeline::sameDocument_data()
{
    QTest::addColumn<QByteArray>("bytes");
    QTest::addColumn<QString>("code"); ///< a diagnostic the input must give, if any
    // Every golden case and example.
    const QDir cases(sourcePath(QStringLiteral("tests/mpml/cases")));
    for (const QString &dir : cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name)) {
        QFile f(cases.filePath(dir + QStringLiteral("/script.mpml3d")));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QTest::newRow(qPrintable(dir)) << f.readAll() << QString();
    }
    const QDir examples(sourcePath(QStringLiteral("examples")));
    for (const QString &name : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files)) {
        QFile f(examples.filePath(name));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QTest::newRow(qPrintable(name)) << f.readAll() << QString();
    }
    // Large ones: many chunks of tokens; the largest more than the reader may queue, so
    // that it waits for the builder.
    const QByteArray big = generate(400 * 1000, false);
    QTest::newRow("400 KB") << big << QStringLiteral("typographic-quote");
    QTest::newRow("400 KB, CR LF") << generate(400 * 1000, true) << QStringLiteral("syntax");
    QTest::newRow("3 MB") << generate(3000 * 1000, false) << QStringLiteral("syntax");
    // Broken after many chunks: a truncated file, a mismatched tag, an undefined entity,
    // nesting too deep (the builder stops while the reader is ahead), a DTD.
    QTest::newRow("truncated") << big.left(big.size() * 2 / 3) << QStringLiteral("xml");
    QByteArray mismatched = big;
    mismatched.replace(mismatched.indexOf("</Sequential>", mismatched.size() / 2), 13,
                       "</Sequentiel>");
    QTest::newRow("mismatched tag") << mismatched << QStringLiteral("xml");
    QByteArray entity = big;
    entity.replace(entity.indexOf("&lt;now", entity.size() / 2), 4, "&nbsp;");
    QTest::newRow("undefined entity") << entity << QStringLiteral("xml");
    QByteArray deep = big;
    QByteArray nest;
    for (int i = 0; i < 300; ++i)
        nest += "<Sequential>";
    deep.insert(deep.indexOf("<Task ", deep.size() / 3), nest);
    QTest::newRow("too deep") << deep << QStringLiteral("too-deep");
    QByteArray dtd = big;
    dtd.insert(dtd.indexOf("<MPML3D"), "<!DOCTYPE MPML3D [ <!ENTITY x SYSTEM \"file:///x\"> ]>\n");
    dtd.replace(dtd.indexOf("&lt;now", dtd.size() / 2), 4, "&x;");
    QTest::newRow("DTD") << dtd << QStringLiteral("xml-entity");
    QTest::newRow("empty") << QByteArray() << QStringLiteral("xml-empty");
    // A start tag with too many attributes is refused wherever it stands (the reader is
    // given the text only up to it, as bytes or as text).
    QByteArray flood;
    for (int i = 0; i < 3000; ++i)
        flood += " a" + QByteArray::number(i) + "=\"x\"";
    for (const double at : {0.25, 0.75}) {
        QByteArray flooded = big;
        flooded.insert(flooded.indexOf("<Task ", qsizetype(double(big.size()) * at)),
                       "<Unknown" + flood + "/>\n");
        QTest::addRow("too many attributes at %d%%", int(at * 100))
            << flooded << QStringLiteral("too-many-attributes");
    }
    // On a known element, after text with characters of two and three bytes.
    QByteArray onTask = big;
    onTask.insert(onTask.indexOf("<Task ", big.size() / 2 - 2000) + 5, flood);
    QTest::newRow("too many attributes on a task")
        << onTask << QStringLiteral("too-many-attributes");

    // The reader is given the file's bytes only when it reads them as UTF-8 too.
    QTest::newRow("BOM") << QByteArray("\xEF\xBB\xBF") + big << QStringLiteral("syntax");
    QByteArray latin = big;
    latin.replace("encoding=\"UTF-8\"", "encoding=\"ISO-8859-1\"");
    QTest::newRow("declares Latin-1") << latin << QStringLiteral("encoding");
    QTest::newRow("no declaration") << big.mid(big.indexOf("<MPML3D")) << QStringLiteral("syntax");
    // Tiny broken files: the reader must say what is wrong, not that the file is cut short.
    QTest::newRow("one byte") << QByteArray("@") << QStringLiteral("xml");
    QTest::newRow("bad markup") << QByteArray("<;") << QStringLiteral("xml");
    QTest::newRow("open tag") << QByteArray("<MPML3D") << QStringLiteral("xml-empty");
    QTest::newRow("control character")
        << QByteArray("<MPML3D><Body><Task name=\"t\"><Action>yuki.speak(\"a\", \x1a\"b\")"
                      "</Action></Task></Body></MPML3D>")
        << QStringLiteral("xml");
    QTest::newRow("no element") << QByteArray("<?xml version=\"1.0\"?>\n<!-- nothing -->\n")
                                << QStringLiteral("xml-empty");
    // What the builder must find in the text where the reader only gives offsets: tags
    // inside comments, CDATA sections, processing instructions and attribute values;
    // empty elements; text with entities and line ends; characters of every UTF-8 length;
    // namespaces.
    const QByteArray tricky =
        "<?xml version=\"1.0\"?>\r\n<!-- <Body> --><MPML3D version=\"1.0\" xmlns:x=\"urn:x\">\r\n"
        "<Head><Title>A &amp; <![CDATA[<b>]]> B\r\nC</Title><Entities>"
        "<Entity type=\"human\" name=\"yuki\"><Property name=\"p\" x:q='a>b/'>v</Property>"
        "</Entity><Entity type=\"user\" name=\"user\"/></Entities></Head>\n"
        "<Body startImmediately=\"t\"><?pi <Task>?><Task name=\"t\"><Sequential>"
        "<Action name=\"q\"> yuki.speak(\"caf\xc3\xa9 \xf0\x9f\x98\x80 &lt;x&gt;\") </Action>"
        "text &#233; <!-- > --> more<Action startOn=\"q[1].end\"> yuki.gaze(user) </Action>"
        "<x:Unknown a=\"&quot;>\"/></Sequential></Task></Body>\n</MPML3D>\n<!-- after -->\n";
    QTest::newRow("tricky") << tricky << QStringLiteral("unexpected-text");
    QByteArray broken = tricky;
    broken.replace("</Sequential>", "</Sequentiel>");
    QTest::newRow("mismatched, tricky") << broken << QStringLiteral("xml");
    QTest::newRow("truncated, tricky") << tricky.left(tricky.size() - 40) << QStringLiteral("xml");
    QTest::newRow("undeclared prefix")
        << QByteArray(tricky).replace("xmlns:x", "xmlns:y") << QStringLiteral("xml");
}

void TestPipeline::sameDocument()
{
    // From the file's bytes and from the decoded text (small texts: the reader reads the
    // text itself, large ones: the UTF-8 made of it), the same document; and parsed
    // again, the same again.
    QFETCH(QByteArray, bytes);
    QFETCH(QString, code);
    const auto doc = parse(bytes);
    const QString a = dump(*doc);
    compareDumps(a, dump(*parseAsText(bytes)), "from text");
    compareDumps(a, dump(*parse(bytes)), "again");
    // The inputs do what they are meant to: hold elements, and break where they should.
    if (bytes.size() > 1000) QVERIFY(doc->elements.size() > 10);
    // (All of its diagnostics: the documents above report the first thousand.)
    ParseLimits unlimited;
    unlimited.maxDiagnostics = std::numeric_limits<qsizetype>::max() / 4;
    const auto all =
        Parser(lang::Registry::builtin(), unlimited).parse(bytes, QStringLiteral("p.mpml3d"));
    ValidatorOptions allChecked;
    allChecked.maxDiagnostics = unlimited.maxDiagnostics;
    const Diagnostics checked = Validator().validate(*all, allChecked);
    if (!code.isEmpty())
        QVERIFY2(std::any_of(checked.begin(), checked.end(),
                             [&](const Diagnostic &d) { return d.code == code; }),
                 qPrintable(formatDiagnosticsText(QStringLiteral("p"), checked).left(2000)));
    // However many there are, the first thousand are reported.
    QVERIFY(doc->diagnostics.size() <= kDiagnosticLimit + 1);
    if (all->diagnostics.size() > kDiagnosticLimit)
        QCOMPARE(doc->diagnostics.last().code, QString(kMoreDiagnosticsCode));
}

void TestPipeline::sameDiagnosticsAfterValidation()
{
    // The generated script holds errors of several kinds; validation sees the same
    // document either way, so it says the same.
    const QByteArray bytes = generate(400 * 1000, false);
    const auto a = parse(bytes);
    const auto b = parseAsText(bytes);
    const Diagnostics da = Validator().validate(*a), db = Validator().validate(*b);
    QVERIFY(da.size() > 100);
    QCOMPARE(formatDiagnosticsText(QStringLiteral("p"), db),
             formatDiagnosticsText(QStringLiteral("p"), da));
    QStringList codes;
    for (const Diagnostic &d : da)
        if (!codes.contains(d.code)) codes << d.code;
    for (const char *expected :
         {"unknown-element", "unknown-attribute", "typographic-quote", "syntax", "wrong-arguments"})
        QVERIFY2(codes.contains(QLatin1String(expected)), qPrintable(codes.join(u' ')));
}

void TestPipeline::largeBlocksComeBack()
{
    // The blocks of a large document are kept when it goes, bounded, and the next parse
    // of the script gets them back; the documents are the same either way.
    const QByteArray bytes = generate(3000 * 1000, false);
    releaseLargeBlocks();
    QCOMPARE(largeBlockStats().kept, size_t(0));
    const QString first = dump(*parse(bytes));
    const LargeBlockStats afterFirst = largeBlockStats();
    if (!largeBlocksKept) {
        QCOMPARE(afterFirst.kept, size_t(0)); // AddressSanitizer must see every block freed
        return;
    }
    QVERIFY(afterFirst.kept > 0);
    QVERIFY(afterFirst.kept <= LargeBlockStats::keepLimit);
    {
        // Two alive at once, and the other way in: each gets blocks of its own.
        const auto a = parse(bytes);
        const auto b = parseAsText(bytes);
        compareDumps(first, dump(*a), "bytes, blocks kept");
        compareDumps(first, dump(*b), "text, blocks kept");
    }
    const LargeBlockStats afterMore = largeBlockStats();
    QVERIFY(afterMore.reused > afterFirst.reused);
    QVERIFY(afterMore.kept <= LargeBlockStats::keepLimit);
    releaseLargeBlocks();
    QCOMPARE(largeBlockStats().kept, size_t(0));
}

void TestPipeline::invalidUtf8()
{
    // Bytes that do not decode: the author gets the encoding error where it is, and the
    // next parse is as usual.
    const QByteArray good = generate(400 * 1000, false);
    QByteArray bad = good;
    const qsizetype at = bad.indexOf("<Task ", bad.size() * 2 / 3);
    bad.insert(at, "\xC3\x28");
    const int line = int(good.left(at).count('\n')) + 1;
    for (int round = 0; round < 3; ++round) {
        const auto doc = parse(bad);
        QCOMPARE(doc->diagnostics.size(), qsizetype(1));
        QCOMPARE(doc->diagnostics.front().code, QStringLiteral("encoding"));
        QCOMPARE(doc->diagnostics.front().range.start.line, line);
        const auto next = parse(good);
        QVERIFY(next->wellFormed);
    }
}

namespace {

/// The threads of this process now.
int threadCount()
{
    return int(QDir(QStringLiteral("/proc/self/task"))
                   .entryList(QDir::Dirs | QDir::NoDotAndDotDot)
                   .size());
}

double cpuSeconds(clockid_t clock)
{
    timespec t{};
    clock_gettime(clock, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

} // namespace

void TestPipeline::parsesOnTheCallersThread()
{
    // Parsing and validating run on the caller's thread (the editor's worker, `check`'s
    // main thread): they start no thread, keep none, and leave the other cores to the
    // rest of the machine, large scripts included.
    if (!QDir(QStringLiteral("/proc/self/task")).exists()) QSKIP("needs /proc");
    const QByteArray bytes = generate(3000 * 1000, false);
    const int before = threadCount();
    const double process0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    const double thread0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    for (int round = 0; round < 3; ++round) {
        const auto doc = parse(bytes);
        QVERIFY(doc->elements.size() > 1000);
        const Diagnostics d = Validator().validate(*doc);
        QVERIFY(d.size() > 100);
        const auto fromText = parseAsText(bytes);
        QCOMPARE(fromText->elements.size(), doc->elements.size());
    }
    const double others = (cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - process0) -
                          (cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - thread0);
    const double mine = cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - thread0;
    QCOMPARE(threadCount(), before);
    // The process's other threads (none of ours) took next to nothing meanwhile.
    QVERIFY2(others < 0.05 * mine,
             qPrintable(QStringLiteral("other threads %1 s, this one %2 s").arg(others).arg(mine)));
}

QTEST_GUILESS_MAIN(TestPipeline)
#include "tst_pipeline.moc"
