// The language layer as an author meets it: golden diagnostics for broken scripts, the
// thesis fragments and the original player's structure accepted, exact source ranges,
// one-click fixes, the schema and the reference in step with the registry, and limits.
#include "mpml/parser.h"
#include "mpml/reference.h"
#include "mpml/schema.h"
#include "mpml/script.h"
#include "mpml/validator.h"
#include "speech/synthesizer.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>

#include <random>

using namespace mpml3d;

namespace {

QString sourcePath(const QString &rel)
{
    return QStringLiteral(MPML3D_SOURCE_DIR "/") + rel;
}

QByteArray readAll(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return f.readAll();
}

QString errorsOf(const Diagnostics &ds)
{
    QString out;
    for (const Diagnostic &d : ds)
        if (d.severity == Severity::Error)
            out += QStringLiteral("%1:%2: %3 [%4]\n")
                       .arg(d.range.start.line)
                       .arg(d.range.start.column)
                       .arg(d.message, d.code);
    return out;
}

/// Wraps body content in a minimal document with yuki, ken and the user.
QString inDocument(const QString &entitiesExtra, const QString &body, const QString &yukiExtra = {})
{
    return QStringLiteral("<MPML3D version=\"1.0\">\n<Head>\n<Entities>\n"
                          "<Entity type=\"human\" name=\"yuki\">%3</Entity>\n"
                          "<Entity type=\"human\" name=\"ken\"/>\n"
                          "<Entity type=\"user\" name=\"user\"/>\n%1"
                          "</Entities>\n</Head>\n<Body>\n%2\n</Body>\n</MPML3D>\n")
        .arg(entitiesExtra, body, yukiExtra);
}

const Diagnostic *findCode(const Diagnostics &ds, const QString &code)
{
    for (const Diagnostic &d : ds)
        if (d.code == code) return &d;
    return nullptr;
}

QString applyFix(const QString &text, const Fix &fix)
{
    // Edits address UTF-8 byte offsets; apply from the back so earlier offsets hold.
    QByteArray bytes = text.toUtf8();
    QList<TextEdit> edits = fix.edits;
    std::sort(edits.begin(), edits.end(), [](const TextEdit &a, const TextEdit &b) {
        return a.range.start.offset > b.range.start.offset;
    });
    for (const TextEdit &e : edits)
        bytes.replace(e.range.start.offset, e.range.end.offset - e.range.start.offset,
                      e.newText.toUtf8());
    return QString::fromUtf8(bytes);
}

} // namespace

class TestLanguage : public QObject
{
    Q_OBJECT

private slots:
    void goldenCases_data();
    void goldenCases();
    void thesisFragments_data();
    void thesisFragments();
    void originalPlayerStructure();
    void sourceRanges();
    void sourceRangesNonAscii();
    void entityInText();
    void textThenCdata();
    void typographicQuoteFix_data();
    void typographicQuoteFix();
    void typographicAttributeQuoteFix();
    void didYouMeanFixes();
    void schemaMatchesRegistry();
    void referenceMatchesRegistry();
    void referenceDocumentsEverything();
    void referenceListsEveryDiagnosticCode();
    void examplesCheckClean_data();
    void examplesCheckClean();
    void charactersStayInTheirPlaces_data();
    void charactersStayInTheirPlaces();
    void brokenCharacterIsAnError();
    void unknownVoiceIsAWarning();
    void nestingLimit();
    void billionLaughs();
    void doctypeAndExternalEntities();
    void sizeLimit();
    void invalidUtf8();
    void attributeLimit_data();
    void attributeLimit();
    void diagnosticLimit_data();
    void diagnosticLimit();
    void diagnosticCollectorStaysBounded();
};

void TestLanguage::goldenCases_data()
{
    QTest::addColumn<QString>("dir");
    const QDir cases(sourcePath(QStringLiteral("tests/mpml/cases")));
    const QStringList names = cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name);
    QVERIFY2(names.size() >= 20, "the golden cases folder is missing or nearly empty");
    for (const QString &n : names)
        QTest::newRow(qPrintable(n)) << cases.absoluteFilePath(n);
}

void TestLanguage::goldenCases()
{
    QFETCH(QString, dir);
    // The shipped characters are the source tree's; paths into the source tree read
    // <source> in the expected diagnostics.
    const ResourceLocator shipped(QStringList{sourcePath(QStringLiteral("resources/characters"))});
    const CheckResult r = checkFile(dir + QStringLiteral("/script.mpml3d"), &shipped);
    QString actual = formatDiagnosticsText(QStringLiteral("script.mpml3d"), r.diagnostics);
    actual.replace(QDir(sourcePath({})).canonicalPath(), QStringLiteral("<source>"));
    const QString expectedPath = dir + QStringLiteral("/expected.txt");
    if (qEnvironmentVariableIsSet("MPML3D_UPDATE_GOLDEN")) {
        QFile f(expectedPath);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(actual.toUtf8());
    }
    const QString expected = QString::fromUtf8(readAll(expectedPath));
    QCOMPARE(actual, expected);
}

void TestLanguage::thesisFragments_data()
{
    QTest::addColumn<QString>("document");
    // Thesis 4.2: a concrete action.
    QTest::newRow("4.2 action") << inDocument(
        {}, QStringLiteral("<Task name=\"t\">\n"
                           "<Action> yuki.speak(\"Hello, my name is Yuki.\") </Action>\n</Task>"));
    // Thesis 4.2: Parallel container.
    QTest::newRow("4.2 parallel") << inDocument(
        {}, QStringLiteral("<Task name=\"t\">\n<Parallel>\n"
                           "<Action> yuki.speak(\"Let's talk about this tomorrow.\") </Action>\n"
                           "<Action> yuki.gesture(\"Invite\") </Action>\n</Parallel>\n</Task>"));
    // Thesis 4.2: subaction synchronization.
    QTest::newRow("4.2 sync") << inDocument(
        {}, QStringLiteral(
                "<Task name=\"t\">\n<Parallel>\n"
                "<Action name=\"yukisQuestion\"> yuki.speak(\"Now what do you think, ken?\") "
                "</Action>\n"
                "<Action name=\"yukiLookAtKen\" startOn=\"yukisQuestion[4].begin\"> yuki.gaze(ken) "
                "</Action>\n</Parallel>\n</Task>"));
    // Thesis 4.3: a perception, and a task started by it.
    QTest::newRow("4.3 perception") << inDocument(
        {}, QStringLiteral("<Perception name=\"yukiSaysTomorrow\"> onEvent(yuki, \"saysWord\", "
                           "\"tomorrow\") </Perception>\n"
                           "<Task name=\"answer\" startOn=\"yukiSaysTomorrow\">\n"
                           "<Action> ken.speak(\"Tomorrow is fine.\") </Action>\n</Task>"));
    // Thesis 4.4: a state parameter, an adverb binding and setStateParameter (the thesis
    // closes the action with <Action>, a typo; it is closed properly here).
    QTest::newRow("4.4 state parameters") << inDocument(
        {},
        QStringLiteral("<Task name=\"t\">\n"
                       "<Action>yuki.setStateParameter(\"arousal\", 0.9, 2.0)</Action>\n</Task>"),
        QStringLiteral(
            "<StateParameter name=\"extraversion\" type=\"float\" value=\"0.8\"/>\n"
            "<StateParameter name=\"arousal\" type=\"float\" value=\"0.2\"/>\n"
            "<AdverbBinding parameter=\"arousal\" gesture=\"beat\" adverb=\"speed\"/>\n"));
}

void TestLanguage::thesisFragments()
{
    QFETCH(QString, document);
    // Against the default character's catalog, which has the thesis's gestures.
    const ResourceLocator shipped(QStringList{sourcePath(QStringLiteral("resources/characters"))});
    const CheckResult r = checkText(document, QStringLiteral("fragment.mpml3d"), &shipped);
    QVERIFY2(!hasErrors(r.diagnostics), qPrintable(errorsOf(r.diagnostics)));
    // Every action's command parsed into entity and command.
    for (const Element &e : r.document->elements)
        if (e.name == u"Action")
            QVERIFY(e.command && !e.command->entity.isEmpty() && !e.command->name.isEmpty());
}

void TestLanguage::originalPlayerStructure()
{
    const QString doc =
        QStringLiteral("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                       "<MPML3D>\n  <Head>\n    <Entities>\n"
                       "      <Entity type=\"human\" name=\"yuki\" resourcePath=\"yuki\">\n"
                       "        <Property name=\"voice\">en+f3</Property>\n"
                       "        <Property name=\"rendererHint\">toon</Property>\n"
                       "      </Entity>\n"
                       "      <Entity type=\"user\" name=\"user\"/>\n"
                       "    </Entities>\n  </Head>\n"
                       "  <Body startImmediately=\"task1\">\n"
                       "    <Task name=\"task1\">\n"
                       "      <Action>yuki.speak(\"Hello.\")</Action>\n"
                       "    </Task>\n  </Body>\n</MPML3D>\n");
    const ResourceLocator noCharacters(QStringList{});
    const CheckResult r = checkText(doc, QStringLiteral("original.mpml3d"), &noCharacters);
    QVERIFY2(!hasErrors(r.diagnostics), qPrintable(errorsOf(r.diagnostics)));
    // The unknown property is accepted and noted; the missing character is a warning.
    const Diagnostic *note = findCode(r.diagnostics, QStringLiteral("unknown-property"));
    QVERIFY(note);
    QCOMPARE(note->severity, Severity::Note);
    const Diagnostic *missing = findCode(r.diagnostics, QStringLiteral("missing-resource"));
    QVERIFY(missing);
    QCOMPARE(missing->severity, Severity::Warning);
    QCOMPARE(missing->range.start.line, 5);
}

void TestLanguage::sourceRanges()
{
    const QString text = QStringLiteral(
        "<MPML3D>\n"                                                                 // line 1
        "<Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>\n" // line 2
        "<Body startImmediately='t'>\n"                                              // line 3
        "  <Task name=\"t\">\n"                                                      // line 4
        "    <Action name=\"q\">  yuki.speak(\"Hi there\", 0.5) </Action>\n"         // line 5
        "  </Task>\n"
        "</Body>\n</MPML3D>\n");
    const auto doc = Parser().parseText(text, QStringLiteral("r.mpml3d"));
    QVERIFY(doc->wellFormed);
    auto at = [&](Span s) {
        const SourceRange r = doc->range(s);
        return QStringLiteral("%1:%2-%3:%4@%5-%6")
            .arg(r.start.line)
            .arg(r.start.column)
            .arg(r.end.line)
            .arg(r.end.column)
            .arg(r.start.offset)
            .arg(r.end.offset);
    };
    auto slice = [&](Span s) { return text.mid(s.begin, s.end - s.begin); };

    const Element *action = nullptr;
    const Element *entity = nullptr;
    const Element *body = nullptr;
    for (const Element &e : doc->elements) {
        if (e.name == u"Action") action = &e;
        if (e.name == u"Entity") entity = &e;
        if (e.name == u"Body") body = &e;
    }
    QVERIFY(action && entity && body);
    // Element, start tag, end tag and name.
    QCOMPARE(slice(action->span),
             QStringLiteral("<Action name=\"q\">  yuki.speak(\"Hi there\", 0.5) </Action>"));
    QCOMPARE(at(action->startTag), QStringLiteral("5:5-5:22@128-145"));
    QCOMPARE(slice(action->endTag), QStringLiteral("</Action>"));
    QCOMPARE(slice(action->nameSpan), QStringLiteral("Action"));
    // An empty element's end tag is its start tag.
    QCOMPARE(slice(entity->span), QStringLiteral("<Entity type=\"human\" name=\"yuki\"/>"));
    QCOMPARE(entity->endTag.begin, entity->startTag.begin);
    // Attributes: name and value, for both quote styles.
    const Attribute *name = entity->attribute(QStringLiteral("name"));
    QVERIFY(name);
    QCOMPARE(slice(name->nameSpan), QStringLiteral("name"));
    QCOMPARE(slice(name->valueSpan), QStringLiteral("yuki"));
    QCOMPARE(at(name->valueSpan), QStringLiteral("2:44-2:48@52-56"));
    const Attribute *start = body->attribute(QStringLiteral("startImmediately"));
    QCOMPARE(slice(start->valueSpan), QStringLiteral("t"));
    QCOMPARE(slice(start->names->first().second), QStringLiteral("t"));
    // Text, the command and each argument.
    QCOMPARE(action->text, QStringLiteral("  yuki.speak(\"Hi there\", 0.5) "));
    QVERIFY(action->command);
    const script::Command &c = *action->command;
    QCOMPARE(slice(c.span), QStringLiteral("yuki.speak(\"Hi there\", 0.5)"));
    QCOMPARE(slice(c.entitySpan), QStringLiteral("yuki"));
    QCOMPARE(slice(c.nameSpan), QStringLiteral("speak"));
    QCOMPARE(slice(c.argsSpan), QStringLiteral("(\"Hi there\", 0.5)"));
    QCOMPARE(c.args.size(), 2);
    QCOMPARE(slice(c.args[0].value.span), QStringLiteral("\"Hi there\""));
    QCOMPARE(c.args[0].value.text, QStringLiteral("Hi there"));
    QCOMPARE(at(c.args[1].value.span), QStringLiteral("5:47-5:50@170-173"));
    QCOMPARE(c.args[1].value.number, 0.5);
}

void TestLanguage::sourceRangesNonAscii()
{
    // Columns count characters; offsets count UTF-8 bytes (é is 2 bytes, 😀 is 4).
    const QString text = QStringLiteral(
        "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>\n"
        "<Body><Task name=\"t\">\n"
        "<!-- café 😀 --><Action>yuki.speak(\"Olé 😀!\") yuki.oops()</Action>\n"
        "</Task></Body></MPML3D>\n");
    const CheckResult r = checkText(text, QStringLiteral("u.mpml3d"));
    const Diagnostic *extra = findCode(r.diagnostics, QStringLiteral("syntax"));
    QVERIFY2(extra, qPrintable(errorsOf(r.diagnostics)));
    QCOMPARE(extra->range.start.line, 3);
    // "<!-- café 😀 --><Action>yuki.speak(\"Olé 😀!\") " is 44 characters before "yuki.oops".
    QCOMPARE(extra->range.start.column, 45);
    const QByteArray bytes = text.toUtf8();
    const qsizetype expectedOffset = bytes.indexOf("yuki.oops");
    QCOMPARE(extra->range.start.offset, expectedOffset);
}

void TestLanguage::entityInText()
{
    // Entities in command text shift positions; ranges still land on the source.
    const QString text = inDocument(
        {},
        QStringLiteral(
            "<Task name=\"t\"><Action>yuki.speak(\"a &amp; b\", &quot;x&quot;)</Action></Task>"));
    const CheckResult r = checkText(text, QStringLiteral("e.mpml3d"));
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("wrong-arguments"));
    QVERIFY2(d, qPrintable(errorsOf(r.diagnostics)));
    const QByteArray bytes = text.toUtf8();
    QCOMPARE(d->range.start.offset, bytes.indexOf("&quot;x&quot;"));
    QCOMPARE(d->range.end.offset, bytes.indexOf("&quot;x&quot;") + 13);
}

void TestLanguage::textThenCdata()
{
    // Found by the fuzzer: a run of text right before a CDATA section in one element.
    const QString text = inDocument(
        {}, QStringLiteral(
                "<Task name=\"t\"><Action> yuki.<![CDATA[speek(\"<b>\")]]></Action></Task>"));
    const CheckResult r = checkText(text, QStringLiteral("c.mpml3d"));
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("unknown-command"));
    QVERIFY2(d, qPrintable(errorsOf(r.diagnostics)));
    const QByteArray bytes = text.toUtf8();
    QCOMPARE(d->range.start.offset, bytes.indexOf("speek"));
    QCOMPARE(d->range.end.offset, bytes.indexOf("speek") + 5);
    QVERIFY(d->range.start.line <= d->range.end.line);
}

void TestLanguage::typographicQuoteFix_data()
{
    QTest::addColumn<QString>("string");
    // Every pair a word processor or a web page makes, and strings whose one quote is
    // already plain (the other fixed by hand, or typed): one fix makes each a plain string.
    const QStringList open = {QStringLiteral("“"), QStringLiteral("‘"), QStringLiteral("„"),
                              QStringLiteral("″"), QStringLiteral("«"), QStringLiteral("‟")};
    const QStringList close = {QStringLiteral("”"), QStringLiteral("’"), QStringLiteral("“"),
                               QStringLiteral("″"), QStringLiteral("»"), QStringLiteral("”")};
    for (qsizetype i = 0; i < open.size(); ++i) {
        QTest::addRow("%s%s", qPrintable(open[i]), qPrintable(close[i]))
            << open[i] + QStringLiteral("Hello") + close[i];
        QTest::addRow("\"%s", qPrintable(close[i])) << QStringLiteral("\"Hello") + close[i];
        QTest::addRow("%s\"", qPrintable(open[i])) << open[i] + QStringLiteral("Hello\"");
    }
}

void TestLanguage::typographicQuoteFix()
{
    QFETCH(QString, string);
    const QString text = inDocument(
        {}, QStringLiteral("<Task name=\"t\"><Action>yuki.speak(%1)</Action></Task>").arg(string));
    const CheckResult r = checkText(text, QStringLiteral("q.mpml3d"));
    const QByteArray bytes = text.toUtf8();
    const Diagnostic *first = nullptr;
    for (const Diagnostic &d : r.diagnostics) {
        if (d.severity != Severity::Error) continue;
        // Each error is at one of the string's quotes and has a fix.
        QVERIFY2(d.code == u"typographic-quote" || d.code == u"unterminated-string",
                 qPrintable(errorsOf(r.diagnostics)));
        QVERIFY2(d.fix, qPrintable(d.message));
        const QString quote = QString::fromUtf8(
            bytes.mid(d.range.start.offset, d.range.end.offset - d.range.start.offset));
        QVERIFY2(quote.size() == 1 && script::isTypographicQuote(quote[0]), qPrintable(quote));
        if (!first) first = &d;
    }
    QVERIFY2(first, qPrintable(errorsOf(r.diagnostics)));
    // Either quote's fix alone leaves a plain string and nothing to fix.
    for (const Diagnostic &d : r.diagnostics) {
        if (d.severity != Severity::Error) continue;
        const QString fixed = applyFix(text, *d.fix);
        QVERIFY2(fixed.contains(QStringLiteral("yuki.speak(\"Hello\")")), qPrintable(fixed));
        const CheckResult after = checkText(fixed, QStringLiteral("q.mpml3d"));
        QVERIFY2(!hasErrors(after.diagnostics), qPrintable(errorsOf(after.diagnostics)));
    }
}

void TestLanguage::typographicAttributeQuoteFix()
{
    const QString text =
        inDocument({}, QStringLiteral("<Task name=″t″><Action>yuki.wait(1)</Action></Task>"));
    const CheckResult r = checkText(text, QStringLiteral("q.mpml3d"));
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("typographic-quote"));
    QVERIFY2(d && d->fix, qPrintable(errorsOf(r.diagnostics)));
    QCOMPARE(d->fix->edits.size(), 2);
    const QString fixed = applyFix(text, *d->fix);
    QVERIFY(fixed.contains(QStringLiteral("<Task name=\"t\">")));
    QVERIFY(!hasErrors(checkText(fixed, QStringLiteral("q.mpml3d")).diagnostics));
}

void TestLanguage::didYouMeanFixes()
{
    const QString text = inDocument(
        {}, QStringLiteral(
                "<Task name=\"t\" priorty=\"2\"><Actoin>yuki.speek(\"Hi\")</Actoin></Task>"));
    QString fixed = text;
    for (int round = 0; round < 3; ++round) {
        const CheckResult r = checkText(fixed, QStringLiteral("f.mpml3d"));
        const auto it = std::find_if(r.diagnostics.begin(), r.diagnostics.end(),
                                     [](const Diagnostic &d) { return d.fix.has_value(); });
        if (it == r.diagnostics.end()) break;
        fixed = applyFix(fixed, *it->fix);
    }
    QVERIFY(fixed.contains(QStringLiteral("priority=\"2\"")));
    QVERIFY(fixed.contains(QStringLiteral("<Action>yuki.speak(\"Hi\")</Action>")));
    const CheckResult after = checkText(fixed, QStringLiteral("f.mpml3d"));
    QVERIFY2(!hasErrors(after.diagnostics), qPrintable(errorsOf(after.diagnostics)));
}

void TestLanguage::schemaMatchesRegistry()
{
    const QByteArray onDisk = readAll(sourcePath(QStringLiteral("resources/schema/mpml3d.xsd")));
    QVERIFY2(onDisk == generateXsd(),
             "resources/schema/mpml3d.xsd differs from `mpml3d schema`: regenerate it with "
             "mpml3d schema > resources/schema/mpml3d.xsd and review the diff");
}

void TestLanguage::referenceMatchesRegistry()
{
    const QByteArray onDisk =
        readAll(sourcePath(QStringLiteral("resources/doc/language-reference.md")));
    QVERIFY2(onDisk == generateReference(),
             "resources/doc/language-reference.md differs from `mpml3d reference`: regenerate "
             "it and review the diff");
}

void TestLanguage::referenceDocumentsEverything()
{
    const QString md = QString::fromUtf8(generateReference());
    const lang::Registry &r = lang::Registry::builtin();
    for (const lang::ElementSpec &e : r.elements()) {
        QVERIFY2(md.contains(QStringLiteral("### %1\n").arg(e.name)), qPrintable(e.name));
        for (const lang::AttributeSpec &a : e.attributes) {
            QVERIFY2(!a.doc.isEmpty(), qPrintable(e.name + u'.' + a.name));
            QVERIFY2(md.contains(QStringLiteral("| `%1` |").arg(a.name)), qPrintable(a.name));
        }
    }
    for (const lang::EntityTypeSpec &t : r.entityTypes()) {
        for (const lang::CommandSpec &c : t.commands) {
            QVERIFY2(md.contains(QStringLiteral("#### `%1.%2`").arg(t.name, c.signature())),
                     qPrintable(c.name));
            // Each command's example is itself a valid command.
            QVERIFY2(script::parseCommand(c.example).value, qPrintable(c.example));
        }
        for (const lang::StateSpec &s : t.states)
            QVERIFY2(md.contains(QStringLiteral("| `%1` |").arg(s.name)), qPrintable(s.name));
    }
}

void TestLanguage::referenceListsEveryDiagnosticCode()
{
    // Every code the golden cases produce is explained in the reference.
    const QString md = QString::fromUtf8(generateReference());
    const QDir cases(sourcePath(QStringLiteral("tests/mpml/cases")));
    QSet<QString> codes;
    static const QRegularExpression code(QStringLiteral("\\[([a-z-]+)\\]$"));
    for (const QString &dir : cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
        const QString text =
            QString::fromUtf8(readAll(cases.filePath(dir + QStringLiteral("/expected.txt"))));
        for (const QString &line : text.split(u'\n'))
            if (const auto m = code.match(line); m.hasMatch()) codes.insert(m.captured(1));
    }
    QVERIFY(codes.size() >= 25);
    for (const QString &c : codes)
        QVERIFY2(md.contains(QStringLiteral("`%1`").arg(c)), qPrintable(c));
}

void TestLanguage::examplesCheckClean_data()
{
    QTest::addColumn<QString>("path");
    const QDir dir(sourcePath(QStringLiteral("examples")));
    const QStringList files = dir.entryList({QStringLiteral("*.mpml3d")}, QDir::Files, QDir::Name);
    QVERIFY(files.size() >= 3);
    for (const QString &f : files)
        QTest::newRow(qPrintable(f)) << dir.absoluteFilePath(f);
}

void TestLanguage::examplesCheckClean()
{
    QFETCH(QString, path);
    const ResourceLocator resources;
    const CheckResult r = checkFile(path, &resources);
    QVERIFY2(!hasErrors(r.diagnostics), qPrintable(errorsOf(r.diagnostics)));
    // Only resource warnings (characters arrive with the engine) are tolerated.
    for (const Diagnostic &d : r.diagnostics)
        QVERIFY2(d.code == u"missing-resource" || d.code == u"unchecked-gestures",
                 qPrintable(d.message));
}

void TestLanguage::charactersStayInTheirPlaces_data()
{
    // A script in ROOT/doc; a character folder ROOT/elsewhere/yuki outside it and outside
    // the shipped characters (ROOT/shipped), and ROOT/shipped/ken inside them. `path` is
    // the resourcePath ("ROOT" stands for the folder), `link` a symlink made beside the
    // script to `linkTo`.
    QTest::addColumn<QString>("path");
    QTest::addColumn<QString>("link");
    QTest::addColumn<QString>("linkTo");
    QTest::addColumn<QString>("code");     // the diagnostic, empty for none
    QTest::addColumn<QString>("pointsTo"); // what its message says the path points to
    QTest::newRow("beside the script") << "chars/amy"
                                       << ""
                                       << ""
                                       << ""
                                       << "";
    QTest::newRow("shipped, by name") << "ken"
                                      << ""
                                      << ""
                                      << ""
                                      << "";
    QTest::newRow("absolute, outside") << "ROOT/elsewhere/yuki"
                                       << ""
                                       << ""
                                       << "resource-outside"
                                       << "ROOT/elsewhere/yuki";
    QTest::newRow("parent folder, outside") << "../elsewhere/yuki"
                                            << ""
                                            << ""
                                            << "resource-outside"
                                            << "ROOT/elsewhere/yuki";
    QTest::newRow("symlink out") << "yuki"
                                 << "yuki"
                                 << "elsewhere/yuki"
                                 << "resource-outside"
                                 << "ROOT/elsewhere/yuki";
    QTest::newRow("symlink to a file out") << "passwd"
                                           << "passwd"
                                           << "/etc/passwd"
                                           << "resource-outside"
                                           << "/etc/passwd";
    QTest::newRow("out of the shipped characters") << "ken/../../elsewhere/yuki"
                                                   << ""
                                                   << ""
                                                   << "resource-outside"
                                                   << "ROOT/elsewhere/yuki";
    QTest::newRow("parent folder, shipped") << "../shipped/ken"
                                            << ""
                                            << ""
                                            << "resource-leaves-folder"
                                            << "ROOT/shipped/ken";
    QTest::newRow("absolute, shipped") << "ROOT/shipped/ken"
                                       << ""
                                       << ""
                                       << "resource-leaves-folder"
                                       << "ROOT/shipped/ken";
    QTest::newRow("symlink to shipped") << "k"
                                        << "k"
                                        << "shipped/ken"
                                        << "resource-leaves-folder"
                                        << "ROOT/shipped/ken";
}

void TestLanguage::charactersStayInTheirPlaces()
{
    QFETCH(QString, path);
    QFETCH(QString, link);
    QFETCH(QString, linkTo);
    QFETCH(QString, code);
    QFETCH(QString, pointsTo);
    QTemporaryDir tmp;
    const QString root = QDir(tmp.path()).canonicalPath();
    path.replace(QStringLiteral("ROOT"), root);
    pointsTo.replace(QStringLiteral("ROOT"), root);
    // Character folders (a model file is what makes one; these do not load, which shows
    // whether they were opened).
    for (const char *folder : {"doc/chars/amy", "elsewhere/yuki", "shipped/ken"}) {
        QVERIFY(QDir(root).mkpath(QString::fromLatin1(folder)));
        QFile f(root + u'/' + QString::fromLatin1(folder) + QStringLiteral("/c.model.xml"));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("not a model");
        QFile g(root + u'/' + QString::fromLatin1(folder) + QStringLiteral("/gestures.xml"));
        QVERIFY(g.open(QIODevice::WriteOnly));
        g.write("<Gestures version=\"1\"/>");
    }
    if (!link.isEmpty())
        QVERIFY(QFile::link(linkTo.startsWith(u'/') ? linkTo : root + u'/' + linkTo,
                            root + QStringLiteral("/doc/") + link));
    const QString script = root + QStringLiteral("/doc/s.mpml3d");
    QFile f(script);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"a\" "
                           "resourcePath=\"%1\"/></Entities></Head></MPML3D>")
                .arg(path)
                .toUtf8());
    f.close();
    const ResourceLocator shipped(QStringList{root + QStringLiteral("/shipped")});
    const CheckResult r = checkFile(script, &shipped);
    const Diagnostic *place = code.isEmpty() ? nullptr : findCode(r.diagnostics, code);
    if (!code.isEmpty()) {
        QVERIFY2(place, qPrintable(formatDiagnosticsText(script, r.diagnostics)));
        QCOMPARE(place->severity,
                 code == u"resource-outside" ? Severity::Error : Severity::Warning);
        QVERIFY2(place->message.contains(QStringLiteral("points to %1").arg(pointsTo)),
                 qPrintable(place->message));
        QCOMPARE(place->range.start.line, 1);
        QCOMPARE(place->range.start.column, 69); // the resourcePath's value
    }
    // A character outside is not opened, so it cannot fail to load; one inside is.
    const Diagnostic *load = findCode(r.diagnostics, QStringLiteral("character-load"));
    QCOMPARE(bool(load), code != u"resource-outside");
    if (load)
        QVERIFY2(load->message.contains(QStringLiteral("c.model.xml")), qPrintable(load->message));
}

void TestLanguage::brokenCharacterIsAnError()
{
    // A character folder beside the script whose model names /etc/passwd as a mesh: the
    // load fails (the file is not opened) and check reports an error, so run refuses.
    QTemporaryDir tmp;
    const QDir dir(tmp.path());
    QVERIFY(dir.mkpath(QStringLiteral("evil")));
    auto write = [&](const QString &name, const QByteArray &bytes) {
        QFile f(dir.filePath(name));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(bytes);
    };
    write(QStringLiteral("evil/evil.model.xml"),
          "<Model version=\"1\" name=\"evil\">\n<Joints><Joint name=\"root\"/></Joints>\n"
          "<Meshes><Mesh file=\"/etc/passwd\"/></Meshes>\n</Model>\n");
    write(QStringLiteral("evil/gestures.xml"), "<Gestures version=\"1\"/>\n");
    write(QStringLiteral("s.mpml3d"),
          "<MPML3D><Head><Entities><Entity type=\"human\" name=\"a\" resourcePath=\"evil\"/>"
          "</Entities></Head></MPML3D>");
    const ResourceLocator noCharacters(QStringList{});
    const CheckResult r = checkFile(dir.filePath(QStringLiteral("s.mpml3d")), &noCharacters);
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("character-load"));
    QVERIFY2(d, qPrintable(formatDiagnosticsText(QStringLiteral("s"), r.diagnostics)));
    QCOMPARE(d->severity, Severity::Error);
    QVERIFY(hasErrors(r.diagnostics));
    QVERIFY2(d->message.contains(QStringLiteral("evil.model.xml:3:15: error: mesh file "
                                                "'/etc/passwd' points to /etc/passwd, outside")),
             qPrintable(d->message));
}

void TestLanguage::unknownVoiceIsAWarning()
{
    if (speech::voiceKnown(QStringLiteral("en")) != 1) QSKIP("espeak-ng is not installed");
    const QString doc =
        inDocument({}, {}, QStringLiteral("<Property name=\"voice\">enn+f3</Property>"));
    const CheckResult r = checkText(doc, QStringLiteral("voice.mpml3d"));
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("unknown-voice"));
    QVERIFY2(d, qPrintable(formatDiagnosticsText(QStringLiteral("voice"), r.diagnostics)));
    QCOMPARE(d->severity, Severity::Warning);
    QCOMPARE(d->range.start.line, 4);
    QCOMPARE(d->range.start.column, 57); // the Property's text
    QVERIFY2(d->message.contains(QStringLiteral("'enn+f3' (did you mean 'en+f3'?)")),
             qPrintable(d->message));
    // It lists the voices that exist.
    for (const char *v : {"the voices that exist are the languages ", " de,", " en,", "+f3"})
        QVERIFY2(d->message.contains(QLatin1StringView(v)), qPrintable(d->message));
    // Known voices and variants are not reported.
    for (const char *voice : {"en", "en+f3", "en-us+m1", "de"}) {
        const CheckResult ok =
            checkText(inDocument({}, {},
                                 QStringLiteral("<Property name=\"voice\">%1</Property>")
                                     .arg(QLatin1StringView(voice))),
                      QStringLiteral("voice.mpml3d"));
        QVERIFY2(!findCode(ok.diagnostics, QStringLiteral("unknown-voice")), voice);
    }
}

void TestLanguage::nestingLimit()
{
    QString deep = QStringLiteral("<MPML3D><Body><Task name=\"t\">");
    for (int i = 0; i < 300; ++i)
        deep += QStringLiteral("<Sequential>");
    for (int i = 0; i < 300; ++i)
        deep += QStringLiteral("</Sequential>");
    deep += QStringLiteral("</Task></Body></MPML3D>");
    const CheckResult r = checkText(deep, QStringLiteral("deep.mpml3d"));
    const Diagnostic *d = findCode(r.diagnostics, QStringLiteral("too-deep"));
    QVERIFY(d);
    QVERIFY(d->message.contains(QStringLiteral("256")));
    QVERIFY(r.document->elements.size() <= 258);
}

void TestLanguage::billionLaughs()
{
    QString doc =
        QStringLiteral("<?xml version=\"1.0\"?>\n<!DOCTYPE MPML3D [\n<!ENTITY lol \"lol\">\n");
    for (int i = 1; i <= 9; ++i) {
        QString refs;
        for (int k = 0; k < 10; ++k)
            refs += QStringLiteral("&lol%1;").arg(i == 1 ? QString() : QString::number(i - 1));
        doc += QStringLiteral("<!ENTITY lol%1 \"%2\">\n").arg(i).arg(refs);
    }
    doc += QStringLiteral("]>\n<MPML3D><Head><Title>&lol9;</Title></Head></MPML3D>\n");
    QElapsedTimer timer;
    timer.start();
    const CheckResult r = checkText(doc, QStringLiteral("lol.mpml3d"));
    QVERIFY(hasErrors(r.diagnostics));
    QVERIFY(findCode(r.diagnostics, QStringLiteral("xml-dtd")));
    // Nothing was expanded to a billion characters.
    for (const Element &e : r.document->elements)
        QVERIFY(e.text.size() < 100000);
}

void TestLanguage::doctypeAndExternalEntities()
{
    const QString doc =
        QStringLiteral("<?xml version=\"1.0\"?>\n"
                       "<!DOCTYPE MPML3D [ <!ENTITY secret SYSTEM \"file:///etc/passwd\"> ]>\n"
                       "<MPML3D><Head><Title>&secret;</Title></Head></MPML3D>\n");
    const CheckResult r = checkText(doc, QStringLiteral("xxe.mpml3d"));
    const Diagnostic *dtd = findCode(r.diagnostics, QStringLiteral("xml-dtd"));
    QVERIFY(dtd);
    QCOMPARE(dtd->range.start.line, 2);
    const Diagnostic *ent = findCode(r.diagnostics, QStringLiteral("xml-entity"));
    QVERIFY(ent);
    QVERIFY2(ent->message.contains(QStringLiteral("&secret;")), qPrintable(ent->message));
    QCOMPARE(ent->range.start.line, 3);
    for (const Element &e : r.document->elements)
        QVERIFY(!e.text.contains(QStringLiteral("root:")));
    // An undeclared entity without any DTD.
    const CheckResult plain = checkText(
        inDocument(
            {}, QStringLiteral("<Task name=\"t\"><Action>yuki.speak(\"&nbsp;\")</Action></Task>")),
        QStringLiteral("n.mpml3d"));
    QVERIFY(hasErrors(plain.diagnostics));
}

void TestLanguage::sizeLimit()
{
    ParseLimits limits;
    limits.maxBytes = 1000;
    const Parser parser(lang::Registry::builtin(), limits);
    const auto doc = parser.parse(QByteArray(2000, ' '), QStringLiteral("big.mpml3d"));
    QCOMPARE(doc->diagnostics.size(), 1);
    QCOMPARE(doc->diagnostics.first().code, QStringLiteral("too-large"));
}

void TestLanguage::invalidUtf8()
{
    QByteArray bytes = "<MPML3D>\n<Head><Title>caf\xe9</Title></Head></MPML3D>\n";
    const auto doc = Parser().parse(bytes, QStringLiteral("latin1.mpml3d"));
    QCOMPARE(doc->diagnostics.size(), 1);
    const Diagnostic &d = doc->diagnostics.first();
    QCOMPARE(d.code, QStringLiteral("encoding"));
    QCOMPARE(d.range.start.line, 2);
    QCOMPARE(d.range.start.column, 17);

    // A UTF-16 file is refused with a position inside the (empty) decoded text.
    const auto utf16 =
        Parser().parse(QByteArray("\xff\xfe<\0M\0>\0", 8), QStringLiteral("u16.mpml3d"));
    QCOMPARE(utf16->diagnostics.size(), 1);
    QCOMPARE(utf16->diagnostics.first().code, QStringLiteral("encoding"));
    QCOMPARE(utf16->diagnostics.first().range.start.line, 1);
    QVERIFY(utf16->sourceMap().lineCount() >= 1);
    QCOMPARE(utf16->sourceMap().pos(0).line, 1);
}

namespace {

/// `count` attributes in the ways XML allows them: quotes of both kinds, white space of
/// every kind around them and around '=', entities and line ends in values.
QString manyAttributes(int count)
{
    QString out;
    out.reserve(count * 12);
    for (int i = 0; i < count; ++i) {
        switch (i % 4) {
        case 0:
            out += QStringLiteral(" a%1=\"x\"").arg(i);
            break;
        case 1:
            out += QStringLiteral("\n\ta%1 = 'y z'").arg(i);
            break;
        case 2:
            out += QStringLiteral(" a%1=\"&amp;\r\nq\"").arg(i);
            break;
        default:
            out += QStringLiteral("\r\n  a%1=''").arg(i);
            break;
        }
    }
    return out;
}

} // namespace

void TestLanguage::attributeLimit_data()
{
    QTest::addColumn<QString>("before"); ///< the text before the tag's '<'
    QTest::addColumn<QString>("name");   ///< the tag's name
    QTest::addColumn<QString>("after");  ///< the text after the attributes
    QTest::addColumn<int>("count");      ///< attributes on the tag
    QTest::addColumn<int>("limit");      ///< ParseLimits::maxAttributes, 0: the default
    QTest::addColumn<int>("how");        ///< 0 bytes, 1 text, 2 bytes that declare Latin-1
    const QString head = QStringLiteral("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    struct Where
    {
        const char *row;
        QString before, name, after;
    };
    const QList<Where> places{
        {"root", head, QStringLiteral("MPML3D"), QStringLiteral("><Body/></MPML3D>\n")},
        {"task", head + QStringLiteral("<MPML3D version=\"1.0\">\n<Body>\n  "),
         QStringLiteral("Task"), QStringLiteral(">\n</Task>\n</Body>\n</MPML3D>\n")},
        {"empty unknown element",
         head + QStringLiteral("<MPML3D version=\"1.0\">\n<Body>\n<Task name=\"t\">\n"),
         QStringLiteral("Thing"), QStringLiteral("/></Task>\n</Body>\n</MPML3D>\n")},
        {"after the root", head + QStringLiteral("<MPML3D version=\"1.0\"><Body/></MPML3D>\n"),
         QStringLiteral("Extra"), QStringLiteral("></Extra>\n")},
    };
    for (const Where &w : places) {
        // The attributes just allowed and one too many, at the default limit and at
        // small ones; a flood of 100,000 (a megabyte in one tag).
        const QList<std::pair<int, int>> counts{{1024, 0}, {1025, 0}, {100000, 0}, {1, 1},
                                                {2, 1},    {10, 10},  {11, 10},    {300, 10}};
        for (const auto &[count, limit] : counts)
            for (int how = 0; how < 3; ++how) {
                static const char *const hows[] = {"bytes", "text", "Latin-1"};
                QTest::addRow("%s, %d attributes, limit %d, %s", w.row, count, limit, hows[how])
                    << w.before << w.name << w.after << count << limit << how;
            }
    }
}

void TestLanguage::attributeLimit()
{
    // A start tag with more attributes than the limit is refused, with its position,
    // before the XML reader (whose checks take the square of the count) reads it; one
    // with as many as the limit is read as usual.
    QFETCH(QString, before);
    QFETCH(QString, name);
    QFETCH(QString, after);
    QFETCH(int, count);
    QFETCH(int, limit);
    QFETCH(int, how);
    if (how == 2) before.replace(QStringLiteral("UTF-8"), QStringLiteral("ISO-8859-1"));
    const QString text = before + u'<' + name + manyAttributes(count) + after;
    ParseLimits limits;
    if (limit > 0) limits.maxAttributes = limit;
    const int allowed = limits.maxAttributes;
    QCOMPARE(allowed, limit > 0 ? limit : 1024);
    const Parser parser(lang::Registry::builtin(), limits);
    const auto doc = how == 1 ? parser.parseText(text, QStringLiteral("a.mpml3d"))
                              : parser.parse(text.toUtf8(), QStringLiteral("a.mpml3d"));
    const Diagnostics all = Validator().validate(*doc);
    const Diagnostic *d = findCode(all, QStringLiteral("too-many-attributes"));
    for (const Element &e : doc->elements)
        QVERIFY(e.attributes.size() <= size_t(allowed));
    if (count <= allowed) {
        QVERIFY2(!d, qPrintable(d ? d->message : QString()));
        if (name != u"Extra") {
            const auto it = std::find_if(doc->elements.begin(), doc->elements.end(),
                                         [&](const Element &e) { return e.name == name; });
            QVERIFY(it != doc->elements.end());
            QCOMPARE(it->attributes.size(), size_t(count));
        }
        return;
    }
    QVERIFY2(d, qPrintable(errorsOf(all).left(2000)));
    QCOMPARE(d->severity, Severity::Error);
    // Where the tag starts: the line and column of its '<'.
    const int line = int(before.count(u'\n')) + 1;
    const int column = int(before.size() - before.lastIndexOf(u'\n'));
    QCOMPARE(d->range.start.line, line);
    QCOMPARE(d->range.start.column, column);
    QVERIFY2(d->message.contains(QStringLiteral("<%1>").arg(name)), qPrintable(d->message));
    QVERIFY2(d->message.contains(QString::number(allowed)), qPrintable(d->message));
    QVERIFY(!doc->wellFormed);
    QVERIFY(hasErrors(all));
    // The tag was never read, and the reader's view of the cut-off text is not reported.
    QVERIFY(std::none_of(doc->elements.begin(), doc->elements.end(),
                         [&](const Element &e) { return e.name == name; }));
    QVERIFY2(!findCode(all, QStringLiteral("xml")), qPrintable(errorsOf(all).left(2000)));
    QVERIFY(!findCode(all, QStringLiteral("xml-empty")));
}

void TestLanguage::diagnosticLimit_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<int>("errors");
    QTest::addColumn<int>("warnings");
    QTest::addColumn<int>("notes");
    QTest::addColumn<int>("limit"); ///< for parser and validator, 0: the default
    auto tasks = [](int n, const QString &pattern) {
        QString out;
        for (int i = 0; i < n; ++i)
            out += pattern.arg(i) + u'\n';
        return out;
    };
    // Problems the validator finds (misspelled elements, with a fix each), problems the
    // parser finds (commands that do not parse), warnings, notes, and mixtures.
    const QString misspelled = QStringLiteral("<Tsak name=\"m%1\"/>");
    // The tasks start on a perception, so that only the problems they are written with
    // are reported (not that nothing starts them).
    const QString go = QStringLiteral("<Perception name=\"go\">onChange(user, \"attention\")"
                                      "</Perception>\n");
    const QString syntax =
        QStringLiteral("<Task name=\"s%1\" startOn=\"go\"><Action>yuki.speak(</Action></Task>");
    const QString warning = QStringLiteral("<Task name=\"w%1\" startOn=\"go\"><Action "
                                           "weight=\"1\">yuki.wait(1)</Action></Task>");
    QTest::newRow("5000 unknown elements")
        << inDocument({}, tasks(5000, misspelled)) << 5000 << 0 << 0 << 0;
    QTest::newRow("3000 syntax errors")
        << inDocument({}, go + tasks(3000, syntax)) << 3000 << 0 << 0 << 0;
    QTest::newRow("parser and validator")
        << inDocument({}, go + tasks(700, syntax) + tasks(700, misspelled) +
                              tasks(700, QString(syntax).replace(QStringLiteral("\"s"),
                                                                 QStringLiteral("\"z"))))
        << 2100 << 0 << 0 << 0;
    QTest::newRow("warnings first, then errors")
        << inDocument({}, go + tasks(1200, warning) + tasks(50, misspelled)) << 50 << 1200 << 0
        << 0;
    QTest::newRow("notes") << inDocument({}, go + tasks(3, warning),
                                         tasks(1500, QStringLiteral(
                                                         "<Property name=\"zz%1\">1</Property>")))
                           << 0 << 3 << 1500 << 0;
    QTest::newRow("exactly the limit")
        << inDocument({}, tasks(1000, misspelled)) << 1000 << 0 << 0 << 0;
    QTest::newRow("one more than the limit")
        << inDocument({}, tasks(1001, misspelled)) << 1001 << 0 << 0 << 0;
    QTest::newRow("limit 1") << inDocument({}, go + tasks(20, syntax)) << 20 << 0 << 0 << 1;
    QTest::newRow("limit 7, mixed")
        << inDocument({}, go + tasks(5, warning) + tasks(30, syntax) + tasks(30, misspelled)) << 60
        << 5 << 0 << 7;
}

void TestLanguage::diagnosticLimit()
{
    // However many problems a file has, it reports the first `limit` by position (the
    // same as with no limit), then one diagnostic that says how many more of each kind
    // there are, as severe as the worst of them; the counts are exact, and the exit
    // status of `check` (any error) is kept.
    QFETCH(QString, text);
    QFETCH(int, errors);
    QFETCH(int, warnings);
    QFETCH(int, notes);
    QFETCH(int, limit);
    const qsizetype max = limit > 0 ? limit : kDiagnosticLimit;
    QCOMPARE(ParseLimits().maxDiagnostics, kDiagnosticLimit);
    QCOMPARE(ValidatorOptions().maxDiagnostics, kDiagnosticLimit);
    QCOMPARE(kDiagnosticLimit, qsizetype(1000));
    ParseLimits unlimitedParse;
    unlimitedParse.maxDiagnostics = std::numeric_limits<qsizetype>::max() / 4;
    ValidatorOptions unlimited;
    unlimited.maxDiagnostics = unlimitedParse.maxDiagnostics;
    const auto fullDoc = Parser(lang::Registry::builtin(), unlimitedParse)
                             .parseText(text, QStringLiteral("d.mpml3d"));
    const Diagnostics full = Validator().validate(*fullDoc, unlimited);
    // The inputs hold what they are meant to.
    auto countOf = [](const Diagnostics &ds, Severity s) {
        return int(std::count_if(ds.begin(), ds.end(),
                                 [&](const Diagnostic &d) { return d.severity == s; }));
    };
    QCOMPARE(countOf(full, Severity::Error), errors);
    QCOMPARE(countOf(full, Severity::Warning), warnings);
    QCOMPARE(countOf(full, Severity::Note), notes);

    {
        ParseLimits limits;
        ValidatorOptions options;
        if (limit > 0) limits.maxDiagnostics = options.maxDiagnostics = limit;
        CheckResult r;
        r.document =
            Parser(lang::Registry::builtin(), limits).parseText(text, QStringLiteral("d.mpml3d"));
        r.diagnostics = Validator().validate(*r.document, options, &r.omitted);
        const qsizetype total = full.size();
        QVERIFY(r.document->diagnostics.size() <= max + 1);
        if (total <= max) {
            QCOMPARE(r.diagnostics.size(), total);
            QCOMPARE(r.omitted.count(), qsizetype(0));
            QVERIFY(!findCode(r.diagnostics, kMoreDiagnosticsCode));
        } else {
            QCOMPARE(r.diagnostics.size(), max + 1);
            QCOMPARE(r.omitted.count(), total - max);
            const Diagnostic &more = r.diagnostics.last();
            QCOMPARE(more.code, QString(kMoreDiagnosticsCode));
            QCOMPARE(more.severity, countOf(full.mid(max), Severity::Error)     ? Severity::Error
                                    : countOf(full.mid(max), Severity::Warning) ? Severity::Warning
                                                                                : Severity::Note);
            QVERIFY2(more.message.contains(QString::number(total - max)), qPrintable(more.message));
            // It points at the first problem left out.
            QCOMPARE(more.range.start, full[max].range.start);
            QCOMPARE(r.omitted.errors, qsizetype(countOf(full.mid(max), Severity::Error)));
            QCOMPARE(r.omitted.warnings, qsizetype(countOf(full.mid(max), Severity::Warning)));
        }
        // The first ones are those an unlimited check reports first.
        const Diagnostics shown = r.diagnostics.first(std::min(max, total));
        QCOMPARE(formatDiagnosticsText(QStringLiteral("d"), shown),
                 formatDiagnosticsText(QStringLiteral("d"), full.first(std::min(max, total))));
        QCOMPARE(hasErrors(r.diagnostics), errors > 0);
        QCOMPARE(r.count(Severity::Error), qsizetype(errors));
        QCOMPARE(r.count(Severity::Warning), qsizetype(warnings));
        QCOMPARE(r.count(Severity::Note), qsizetype(notes));
        // What `check` prints is bounded the same way, as text and as JSON.
        const QString printed = formatDiagnosticsText(QStringLiteral("d"), r.diagnostics);
        QVERIFY(printed.count(u'\n') <= 3 * (max + 1));
        QCOMPARE(QJsonDocument::fromJson(formatDiagnosticsJson(QStringLiteral("d"), r.diagnostics))
                     .array()
                     .size(),
                 r.diagnostics.size());
    }
    // checkText (the editor's live validation) and checkFile (`mpml3d check`) hold to the
    // default limit.
    if (limit == 0) {
        const CheckResult r = checkText(text, QStringLiteral("d.mpml3d"));
        QCOMPARE(r.diagnostics.size(), std::min(full.size(), max + 1));
        QCOMPARE(r.count(Severity::Error), qsizetype(errors));
    }
}

void TestLanguage::diagnosticCollectorStaysBounded()
{
    // Diagnostics in any order (backwards, shuffled, with equal positions): the collector
    // never holds more than twice its limit, and keeps what sorting all of them and taking
    // the first would keep, counting the rest exactly.
    for (const int order : {0, 1, 2}) {
        constexpr qsizetype limit = 100, n = 50000;
        std::mt19937 random(42);
        Diagnostics all;
        all.reserve(n);
        for (qsizetype i = 0; i < n; ++i) {
            Diagnostic d;
            const qsizetype at = order == 0   ? n - i
                                 : order == 1 ? qsizetype(random() % 5000)
                                              : i / 7;
            d.range = {{1, int(at) + 1, at}, {1, int(at) + 2, at + 1}};
            d.severity = Severity(random() % 3);
            d.code = QStringLiteral("c%1").arg(random() % 4);
            d.message = QStringLiteral("m%1").arg(i);
            all.append(d);
        }
        DiagnosticCollector collector(limit);
        for (const Diagnostic &d : all) {
            collector.add(d).message += QStringLiteral("!"); // completed by the caller
            QVERIFY(collector.held() <= 2 * limit);
        }
        OmittedDiagnostics omitted;
        const Diagnostics kept = collector.take(&omitted);
        Diagnostics expected = all;
        sortDiagnostics(expected);
        QCOMPARE(kept.size(), limit + 1);
        for (qsizetype i = 0; i < limit; ++i) {
            QCOMPARE(kept[i].message, expected[i].message + QStringLiteral("!"));
            QCOMPARE(kept[i].range, expected[i].range);
        }
        QCOMPARE(omitted.count(), n - limit);
        qsizetype errors = 0;
        for (qsizetype i = limit; i < n; ++i)
            errors += expected[i].severity == Severity::Error;
        QCOMPARE(omitted.errors, errors);
        QCOMPARE(omitted.first.start.offset, expected[limit].range.start.offset);
        QCOMPARE(kept.last().code, QString(kMoreDiagnosticsCode));
        QCOMPARE(collector.held(), qsizetype(0));
    }
}

QTEST_GUILESS_MAIN(TestLanguage)
#include "tst_language.moc"
