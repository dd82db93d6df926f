// The conventions of the command line (issue 23): every command has --help (and -h) on
// stdout with exit status 0, --version, a usage error on stderr with exit status 2, and
// the man page and bash completion are generated from the same definitions.
#include "waits.h"

#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

namespace {

struct Run
{
    int exitCode = -1;
    QByteArray out, err;
};

Run run(const QStringList &args)
{
    QProcess p;
    p.start(QStringLiteral(MPML3D_CLI), args);
    const bool finished = p.waitForFinished(mpml3d::test::kProcessTimeoutMs);
    return {finished && p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            p.readAllStandardOutput(), p.readAllStandardError()};
}

/// Every command of the tool, as typed.
const QStringList kCommands{
    QStringLiteral("check"),           QStringLiteral("run"),
    QStringLiteral("graph"),           QStringLiteral("import"),
    QStringLiteral("anim weights"),    QStringLiteral("anim sample"),
    QStringLiteral("anim transition"), QStringLiteral("anim trigger"),
    QStringLiteral("render"),          QStringLiteral("play"),
    QStringLiteral("schema"),          QStringLiteral("reference"),
    QStringLiteral("paths"),           QStringLiteral("help"),
};

/// The long options a synopsis names ("[--format text|json]" -> "--format").
QStringList synopsisOptions(const QString &synopsis)
{
    QStringList options;
    const QRegularExpression re(QStringLiteral("--[a-z][a-z-]*"));
    for (auto it = re.globalMatch(synopsis); it.hasNext();)
        options << it.next().captured(0);
    options.removeDuplicates();
    return options;
}

} // namespace

class TestCliHelp : public QObject
{
    Q_OBJECT

private slots:
    void commandHelp_data()
    {
        QTest::addColumn<QString>("command");
        QTest::addColumn<QString>("helpFlag");
        for (const QString &c : kCommands)
            for (const char *flag : {"--help", "-h"})
                QTest::newRow(qPrintable(c + u' ' + QLatin1StringView(flag)))
                    << c << QString::fromLatin1(flag);
    }

    // Help goes to stdout with exit status 0 and names the command, its options (those
    // of its synopsis in `mpml3d help`), its arguments and the exit statuses. render and
    // play answer without a display.
    void commandHelp()
    {
        QFETCH(QString, command);
        QFETCH(QString, helpFlag);
        const Run r = run(command.split(u' ') + QStringList{helpFlag});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.err.isEmpty(), r.err.constData());
        const QString help = QString::fromUtf8(r.out);
        QVERIFY2(help.startsWith(QStringLiteral("Usage: mpml3d %1 [options]").arg(command)),
                 qPrintable(help));
        QVERIFY(help.contains(QStringLiteral("Exit status:\n  0  ")));
        QVERIFY(help.contains(QStringLiteral("\n  2  the command line is wrong")));
        QVERIFY(help.contains(QStringLiteral("--version")));
        // The synopsis that `mpml3d help` lists, and each of its options explained.
        const QString list = QString::fromUtf8(run({QStringLiteral("help")}).out);
        const qsizetype at = list.indexOf(QStringLiteral("\n  ") + command);
        QVERIFY2(at >= 0, qPrintable(command + QStringLiteral(" is not listed by mpml3d help")));
        const QString entry = list.mid(at, list.indexOf(QStringLiteral("\n      "), at) - at);
        for (const QString &option : synopsisOptions(entry))
            QVERIFY2(help.contains(QRegularExpression(QStringLiteral("\n  (-\\w, )?") + option +
                                                      QStringLiteral("[ \n]"))),
                     qPrintable(command + QStringLiteral(": ") + option +
                                QStringLiteral(" is not explained")));
        // `mpml3d help COMMAND` says the same.
        const Run same = run(QStringList{QStringLiteral("help")} + command.split(u' '));
        QCOMPARE(same.exitCode, 0);
        QCOMPARE(same.out, r.out);
    }

    void usageErrors_data()
    {
        QTest::addColumn<QString>("command");
        for (const QString &c : kCommands)
            QTest::newRow(qPrintable(c)) << c;
    }

    // An unknown option is a usage error: exit status 2, the message and the usage on
    // stderr, nothing on stdout.
    void usageErrors()
    {
        QFETCH(QString, command);
        const Run r = run(command.split(u' ') + QStringList{QStringLiteral("--no-such-option")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.out.isEmpty());
        QVERIFY2(
            r.err.contains(("mpml3d " + command + ": Unknown option 'no-such-option'").toUtf8()),
            r.err.constData());
        QVERIFY2(r.err.contains(("Usage: mpml3d " + command + " [options]").toUtf8()),
                 r.err.constData());
        QVERIFY(r.err.contains(("mpml3d " + command + " --help").toUtf8()));
    }

    void version()
    {
        for (const QStringList &args :
             {QStringList{QStringLiteral("--version")},
              QStringList{QStringLiteral("check"), QStringLiteral("--version")},
              QStringList{QStringLiteral("render"), QStringLiteral("--version")}}) {
            const Run r = run(args);
            QCOMPARE(r.exitCode, 0);
            QVERIFY2(QRegularExpression(QStringLiteral("^mpml3d \\d+\\.\\d+\\.\\d+\n$"))
                         .match(QString::fromUtf8(r.out))
                         .hasMatch(),
                     r.out.constData());
        }
    }

    // No command, or one that does not exist: exit status 2 and the list on stderr.
    void unknownCommands()
    {
        for (const QStringList &args : {QStringList{}, QStringList{QStringLiteral("frobnicate")},
                                        QStringList{QStringLiteral("anim")},
                                        QStringList{QStringLiteral("anim"), QStringLiteral("x")}}) {
            const Run r = run(args);
            QCOMPARE(r.exitCode, 2);
            QVERIFY(r.out.isEmpty());
            QVERIFY2(r.err.contains("Usage:"), r.err.constData());
        }
        const Run r = run({QStringLiteral("help"), QStringLiteral("frobnicate")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.err.contains("no command 'frobnicate'"));
    }

    // The man page has a section for every command with each of its options.
    void manPage()
    {
        const Run r = run({QStringLiteral("help"), QStringLiteral("--man")});
        QCOMPARE(r.exitCode, 0);
        const QString man = QString::fromUtf8(r.out);
        QVERIFY(man.contains(QStringLiteral(".TH MPML3D 1")));
        QVERIFY(man.contains(QStringLiteral(".SH EXIT STATUS")));
        QVERIFY(man.contains(QStringLiteral("MPML3D_DATA_DIR")));
        for (const QString &command : kCommands) {
            QVERIFY2(man.contains(QStringLiteral(".SS \"mpml3d %1").arg(command)),
                     qPrintable(command));
            const QString help = QString::fromUtf8(
                run(command.split(u' ') + QStringList{QStringLiteral("--help")}).out);
            const QRegularExpression option(QStringLiteral("\n  (?:-\\w, )?--([a-z-]+)"));
            for (auto it = option.globalMatch(help); it.hasNext();) {
                const QString name = it.next().captured(1);
                if (name == u"help" || name == u"version" || name == u"data-dir") continue;
                QString escaped = name;
                escaped.replace(u'-', QStringLiteral("\\-"));
                QVERIFY2(man.contains(QStringLiteral("\\fB\\-\\-%1\\fR").arg(escaped)),
                         qPrintable(command + QStringLiteral(" --") + name));
            }
        }
        // troff accepts it (man's own check, where man is installed).
        if (QStandardPaths::findExecutable(QStringLiteral("groff")).isEmpty()) return;
        QTemporaryDir dir;
        QFile page(dir.filePath(QStringLiteral("mpml3d.1")));
        QVERIFY(page.open(QIODevice::WriteOnly));
        page.write(r.out);
        page.close();
        QProcess groff;
        groff.start(QStringLiteral("groff"), {QStringLiteral("-man"), QStringLiteral("-ww"),
                                              QStringLiteral("-z"), page.fileName()});
        QVERIFY(groff.waitForFinished(mpml3d::test::kProcessTimeoutMs));
        QCOMPARE(groff.exitCode(), 0);
        QVERIFY2(groff.readAllStandardError().isEmpty(), "groff warns");
    }

    // The completion script is valid bash and completes commands, options and values.
    void bashCompletion()
    {
        const Run r = run({QStringLiteral("help"), QStringLiteral("--completion")});
        QCOMPARE(r.exitCode, 0);
        QTemporaryDir dir;
        QFile script(dir.filePath(QStringLiteral("mpml3d")));
        QVERIFY(script.open(QIODevice::WriteOnly));
        script.write(r.out);
        script.close();
        auto complete = [&](const QString &words, int current) {
            QProcess bash;
            bash.start(QStringLiteral("bash"),
                       {QStringLiteral("-c"),
                        QStringLiteral("source \"$0\"; COMP_WORDS=(%1); COMP_CWORD=%2; _mpml3d; "
                                       "echo \"${COMPREPLY[*]}\"")
                            .arg(words)
                            .arg(current),
                        script.fileName()});
            bash.waitForFinished(mpml3d::test::kProcessTimeoutMs);
            return QString::fromUtf8(bash.readAllStandardOutput()).trimmed();
        };
        QCOMPARE(complete(QStringLiteral("mpml3d ch"), 1), QStringLiteral("check"));
        QCOMPARE(complete(QStringLiteral("mpml3d anim tr"), 2),
                 QStringLiteral("transition trigger"));
        QCOMPARE(complete(QStringLiteral("mpml3d graph --format ''"), 3),
                 QStringLiteral("dot svg json"));
        QCOMPARE(complete(QStringLiteral("mpml3d render --sk"), 2), QStringLiteral("--skinning"));
        QCOMPARE(complete(QStringLiteral("mpml3d anim transition --variant C1A"), 4),
                 QStringLiteral("C1A C1AL C1ALS"));
    }
};

QTEST_GUILESS_MAIN(TestCliHelp)
#include "tst_clihelp.moc"
