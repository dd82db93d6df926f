// Large scripts are read on two cores: cut in two at a tag, each part read and built on a
// core of its own (or, where they cannot be cut, with the XML reader on a thread of its
// own, ahead of the document builder). An author must get the very same document and
// diagnostics every way: every range, every decoded text, every parsed command, every
// message. These tests parse each input every way and compare everything the document
// holds.
#include "mpml/largeblocks.h"
#include "mpml/parser.h"
#include "mpml/validator.h"

#include <QDir>
#include <QFile>
#include <QtTest>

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

enum class Mode {
    Inline,    ///< one thread
    Pipelined, ///< the reader on a thread of its own
    Split,     ///< cut in two, each part on a thread
};

std::shared_ptr<const Document> parse(const QByteArray &bytes, Mode mode, double splitAt = 0.5)
{
    ParseLimits limits;
    constexpr qsizetype never = std::numeric_limits<qsizetype>::max();
    limits.pipelineThreshold = mode == Mode::Pipelined ? 0 : never;
    limits.splitThreshold = mode == Mode::Split ? 0 : never;
    limits.splitAt = splitAt;
    limits.cores = 2; // on a machine with one core too: its two threads then take turns
    return Parser(lang::Registry::builtin(), limits).parse(bytes, QStringLiteral("p.mpml3d"));
}

/// Fails with the first difference of two dumps rather than megabytes of them.
void compareDumps(const QString &a, const QString &b, const char *what)
{
    if (a == b) return;
    qsizetype i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i])
        ++i;
    QFAIL(qPrintable(QStringLiteral("documents differ at %1:\ninline: %2\n%3: %4")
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
    void bytesAndTextAgree_data() { sameDocument_data(); }
    void bytesAndTextAgree();
    void validationOnTwoCores_data() { sameDocument_data(); }
    void validationOnTwoCores();
    void sameDiagnosticsAfterValidation();
    void cutAnywhere_data();
    void cutAnywhere();
    void largeBlocksComeBack();
    void invalidUtf8CallsOffTheCut();
    void learnedCutGivesTheSameDocument();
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
    // A start tag with too many attributes is refused in either part, and on an element
    // open at the cut (whose start tag the second part's reader reads first).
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
    // On a task whose start tag spans the middle, where the cut then comes.
    QByteArray openAtCut = big;
    openAtCut.insert(openAtCut.indexOf("<Task ", big.size() / 2 - 2000) + 5, flood);
    QTest::newRow("too many attributes open at the cut")
        << openAtCut << QStringLiteral("too-many-attributes");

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
}

void TestPipeline::sameDocument()
{
    QFETCH(QByteArray, bytes);
    QFETCH(QString, code);
    const auto inlineDoc = parse(bytes, Mode::Inline);
    const QString a = dump(*inlineDoc);
    compareDumps(a, dump(*parse(bytes, Mode::Pipelined)), "pipelined");
    const auto split = parse(bytes, Mode::Split);
    compareDumps(a, dump(*split), "split");
    // Large well-formed inputs are cut (broken ones may be, where the cut comes first),
    // unless a DOCTYPE or the declaration of another encoding keeps them in one piece.
    const bool keptWhole = code == u"xml-entity" || code == u"encoding";
    if (inlineDoc->wellFormed && bytes.size() > 100000)
        QCOMPARE(split->parts.size(), size_t(keptWhole ? 0 : 1));
    // The inputs do what they are meant to: hold elements, and break where they should.
    if (bytes.size() > 1000) QVERIFY(inlineDoc->elements.size() > 10);
    // (All of its diagnostics: the documents above report the first thousand.)
    ParseLimits unlimited;
    unlimited.maxDiagnostics = std::numeric_limits<qsizetype>::max() / 4;
    const auto all =
        Parser(lang::Registry::builtin(), unlimited).parse(bytes, QStringLiteral("p.mpml3d"));
    if (!code.isEmpty())
        QVERIFY2(
            std::any_of(all->diagnostics.begin(), all->diagnostics.end(),
                        [&](const Diagnostic &d) { return d.code == code; }),
            qPrintable(formatDiagnosticsText(QStringLiteral("p"), all->diagnostics).left(2000)));
    // However many there are, the first thousand are reported, the same every way.
    QVERIFY(inlineDoc->diagnostics.size() <= kDiagnosticLimit + 1);
    if (all->diagnostics.size() > kDiagnosticLimit)
        QCOMPARE(inlineDoc->diagnostics.last().code, QString(kMoreDiagnosticsCode));
}

void TestPipeline::validationOnTwoCores()
{
    // Every case and example (small: forced), checked on one core and on two.
    QFETCH(QByteArray, bytes);
    const auto doc = parse(bytes, Mode::Inline);
    ValidatorOptions oneCore, twoCores;
    oneCore.parallelThreshold = std::numeric_limits<size_t>::max();
    oneCore.cores = 1;
    twoCores.parallelThreshold = 0;
    twoCores.cores = 2;
    QCOMPARE(formatDiagnosticsText(QStringLiteral("p"), Validator().validate(*doc, twoCores)),
             formatDiagnosticsText(QStringLiteral("p"), Validator().validate(*doc, oneCore)));
}

void TestPipeline::bytesAndTextAgree()
{
    // parse() hands the reader the file's UTF-8 bytes, parseText() the decoded text.
    QFETCH(QByteArray, bytes);
    const auto fromBytes = parse(bytes, Mode::Split);
    QByteArrayView body(bytes);
    if (body.startsWith("\xEF\xBB\xBF")) body = body.sliced(3);
    const auto fromText = Parser().parseText(QString::fromUtf8(body), QStringLiteral("p.mpml3d"));
    QCOMPARE(dump(*fromBytes), dump(*fromText));
}

void TestPipeline::sameDiagnosticsAfterValidation()
{
    // The generated script holds errors of several kinds; validation sees the same
    // document either way, so it says the same.
    const QByteArray bytes = generate(400 * 1000, false);
    const auto a = parse(bytes, Mode::Inline);
    const auto b = parse(bytes, Mode::Split);
    const Diagnostics da = Validator().validate(*a), db = Validator().validate(*b);
    QVERIFY(da.size() > 100);
    QCOMPARE(formatDiagnosticsText(QStringLiteral("p"), db),
             formatDiagnosticsText(QStringLiteral("p"), da));
    // Checked on one core or on two (half of the elements each), the same again.
    ValidatorOptions oneCore, twoCores;
    oneCore.parallelThreshold = std::numeric_limits<size_t>::max();
    oneCore.cores = 1;
    twoCores.parallelThreshold = 0;
    twoCores.cores = 2;
    const QString serial =
        formatDiagnosticsText(QStringLiteral("p"), Validator().validate(*a, oneCore));
    QCOMPARE(formatDiagnosticsText(QStringLiteral("p"), da), serial);
    QCOMPARE(formatDiagnosticsText(QStringLiteral("p"), Validator().validate(*a, twoCores)),
             serial);
    QStringList codes;
    for (const Diagnostic &d : da)
        if (!codes.contains(d.code)) codes << d.code;
    for (const char *expected :
         {"unknown-element", "unknown-attribute", "typographic-quote", "syntax", "wrong-arguments"})
        QVERIFY2(codes.contains(QLatin1String(expected)), qPrintable(codes.join(u' ')));
}

void TestPipeline::cutAnywhere_data()
{
    QTest::addColumn<QByteArray>("bytes");
    QTest::addColumn<bool>("cuts"); ///< whether some cut must hold
    const QDir cases(sourcePath(QStringLiteral("tests/mpml/cases")));
    for (const QString &dir : cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name)) {
        QFile f(cases.filePath(dir + QStringLiteral("/script.mpml3d")));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QTest::newRow(qPrintable(dir)) << f.readAll() << false;
    }
    const QDir examples(sourcePath(QStringLiteral("examples")));
    for (const QString &name : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files)) {
        QFile f(examples.filePath(name));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QTest::newRow(qPrintable(name)) << f.readAll() << true;
    }
    // What the scan for a cut must see through: tags inside comments, CDATA sections,
    // processing instructions and attribute values; empty elements; text with entities
    // and line ends on both sides of a cut; namespaces declared outside it.
    const QByteArray tricky =
        "<?xml version=\"1.0\"?>\r\n<!-- <Body> --><MPML3D version=\"1.0\" xmlns:x=\"urn:x\">\r\n"
        "<Head><Title>A &amp; <![CDATA[<b>]]> B\r\nC</Title><Entities>"
        "<Entity type=\"human\" name=\"yuki\"><Property name=\"p\" x:q='a>b/'>v</Property>"
        "</Entity><Entity type=\"user\" name=\"user\"/></Entities></Head>\n"
        "<Body startImmediately=\"t\"><?pi <Task>?><Task name=\"t\"><Sequential>"
        "<Action name=\"q\"> yuki.speak(\"caf\xc3\xa9 \xf0\x9f\x98\x80 &lt;x&gt;\") </Action>"
        "text &#233; <!-- > --> more<Action startOn=\"q[1].end\"> yuki.gaze(user) </Action>"
        "<x:Unknown a=\"&quot;>\"/></Sequential></Task></Body>\n</MPML3D>\n<!-- after -->\n";
    QTest::newRow("tricky") << tricky << true;
    QByteArray broken = tricky;
    broken.replace("</Sequential>", "</Sequentiel>");
    QTest::newRow("mismatched") << broken << false;
    QTest::newRow("truncated") << tricky.left(tricky.size() - 40) << false;
    QTest::newRow("undeclared prefix") << QByteArray(tricky).replace("xmlns:x", "xmlns:y") << false;
}

void TestPipeline::cutAnywhere()
{
    // Cut at every tag (the first place from each byte on where a cut may be): the
    // document is the same as read in one piece, whether the cut holds or not.
    QFETCH(QByteArray, bytes);
    QFETCH(bool, cuts);
    const QString whole = dump(*parse(bytes, Mode::Inline));
    int held = 0;
    qsizetype previous = -1;
    for (qsizetype at = 0; at < bytes.size(); ++at) {
        if (bytes[at] != '>') continue;
        // Cut right after this '>': ask for the byte just before it, so that rounding
        // the fraction cannot land on the next one.
        const double fraction = (double(at) + 0.5) / double(bytes.size());
        const auto doc = parse(bytes, Mode::Split, fraction);
        held += int(doc->parts.size());
        const QString d = dump(*doc);
        if (d != whole) {
            qWarning("cut near byte %lld", qlonglong(at));
            compareDumps(whole, d, "cut");
            return;
        }
        previous = at;
    }
    QVERIFY(previous > 0);
    // The cuts must hold where they can: in every well-formed file the reader is given
    // as bytes (64 and more), and at many of the tags of the larger ones.
    const auto doc = parse(bytes, Mode::Inline);
    if (doc->wellFormed && bytes.size() >= 64 && !bytes.contains("<!DOCTYPE")) QVERIFY(held > 0);
    if (cuts) QVERIFY2(held > 10, qPrintable(QString::number(held)));
}

void TestPipeline::largeBlocksComeBack()
{
    // The blocks of a large document are kept when it goes, bounded, and the next parse
    // of the script gets them back; the documents are the same either way.
    const QByteArray bytes = generate(3000 * 1000, false);
    releaseLargeBlocks();
    QCOMPARE(largeBlockStats().kept, size_t(0));
    const QString first = dump(*parse(bytes, Mode::Split));
    const LargeBlockStats afterFirst = largeBlockStats();
    if (!largeBlocksKept) {
        QCOMPARE(afterFirst.kept, size_t(0)); // AddressSanitizer must see every block freed
        return;
    }
    QVERIFY(afterFirst.kept > 0);
    QVERIFY(afterFirst.kept <= LargeBlockStats::keepLimit);
    {
        // Two alive at once, and another kind of parse: each gets blocks of its own.
        const auto a = parse(bytes, Mode::Split);
        const auto b = parse(bytes, Mode::Inline);
        compareDumps(first, dump(*a), "split, blocks kept");
        compareDumps(first, dump(*b), "inline, blocks kept");
    }
    const LargeBlockStats afterMore = largeBlockStats();
    QVERIFY(afterMore.reused > afterFirst.reused);
    QVERIFY(afterMore.kept <= LargeBlockStats::keepLimit);
    releaseLargeBlocks();
    QCOMPARE(largeBlockStats().kept, size_t(0));
}

void TestPipeline::invalidUtf8CallsOffTheCut()
{
    // The other core scans a large file for the cut while this one decodes it. Bytes
    // that do not decode call the second part off: the author gets the encoding error,
    // and the next parse is cut as usual (nothing is left waiting).
    const QByteArray good = generate(400 * 1000, false);
    QByteArray bad = good;
    const qsizetype at = bad.indexOf("<Task ", bad.size() * 2 / 3);
    bad.insert(at, "\xC3\x28");
    const int line = int(good.left(at).count('\n')) + 1;
    for (int round = 0; round < 3; ++round) {
        const auto doc = parse(bad, Mode::Split);
        QCOMPARE(doc->diagnostics.size(), qsizetype(1));
        QCOMPARE(doc->diagnostics.front().code, QStringLiteral("encoding"));
        QCOMPARE(doc->diagnostics.front().range.start.line, line);
        const auto next = parse(good, Mode::Split);
        QCOMPARE(next->parts.size(), size_t(1));
        QVERIFY(next->wellFormed);
    }
}

void TestPipeline::learnedCutGivesTheSameDocument()
{
    // By default the cut moves to where the two cores came out even on the scripts parsed
    // before: parse after parse it may be elsewhere, and the document is the same.
    const QByteArray bytes = generate(3000 * 1000, false);
    const QString whole = dump(*parse(bytes, Mode::Inline));
    ParseLimits limits; // default limits (the learned cut), on two cores on any machine
    limits.cores = 2;
    QVERIFY(limits.splitAt < 0);
    const Parser parser(lang::Registry::builtin(), limits);
    for (int round = 0; round < 6; ++round) {
        const auto doc = parser.parse(bytes, QStringLiteral("p.mpml3d"));
        QCOMPARE(doc->parts.size(), size_t(1));
        compareDumps(whole, dump(*doc), "learned cut");
    }
}

QTEST_GUILESS_MAIN(TestPipeline)
#include "tst_pipeline.moc"
