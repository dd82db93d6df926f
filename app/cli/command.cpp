#include "command.h"

#include "presentation.h"

#include "mpml/datadirs.h"

#include <QFileInfo>
#include <QRegularExpression>

#include <cstdio>

#ifndef MPML3D_VERSION
#error "MPML3D_VERSION is defined by app/CMakeLists.txt"
#endif

namespace mpml3d::cli {

namespace {

constexpr qsizetype kWidth = 79;

const QCommandLineOption &helpOption()
{
    static const QCommandLineOption o({QStringLiteral("h"), QStringLiteral("help")},
                                      QStringLiteral("Displays help on this command."));
    return o;
}

const QCommandLineOption &versionOption()
{
    static const QCommandLineOption o(QStringLiteral("version"),
                                      QStringLiteral("Displays the version of mpml3d."));
    return o;
}

const QCommandLineOption &dataDirOption()
{
    static const QCommandLineOption o(
        QStringLiteral("data-dir"),
        QStringLiteral("Takes the shipped characters from DIR (an installed share/mpml3d-studio "
                       "or a source checkout) rather than those found beside the program; "
                       "the environment variable MPML3D_DATA_DIR says the same."),
        QStringLiteral("dir"));
    return o;
}

QList<QCommandLineOption> allOptions(const Command &c)
{
    QList<QCommandLineOption> all = c.options;
    if (c.takesDataDir) all << dataDirOption();
    return all + QList<QCommandLineOption>{helpOption(), versionOption()};
}

/// "-h, --help" or "--format <format>", as QCommandLineParser's help writes them.
QString optionLabel(const QCommandLineOption &o)
{
    QStringList names;
    for (const QString &n : o.names())
        names << (n.size() == 1 ? QStringLiteral("-") : QStringLiteral("--")) + n;
    QString label = names.join(QStringLiteral(", "));
    if (!o.valueName().isEmpty()) label += QStringLiteral(" <%1>").arg(o.valueName());
    return label;
}

QString optionDescription(const QCommandLineOption &o)
{
    QString d = o.description();
    const QStringList defaults = o.defaultValues();
    if (!defaults.isEmpty() && !defaults.front().isEmpty())
        d += QStringLiteral(" [default: %1]").arg(defaults.join(u','));
    return d;
}

/// `text` in lines of at most `width` characters, each after `indent` spaces.
QString wrap(const QString &text, qsizetype indent, qsizetype width = kWidth)
{
    QString out, line;
    const QString pad(indent, u' ');
    for (const QString &word : text.split(u' ', Qt::SkipEmptyParts)) {
        if (!line.isEmpty() && indent + line.size() + 1 + word.size() > width) {
            out += pad + line + u'\n';
            line.clear();
        }
        line += (line.isEmpty() ? QString() : QStringLiteral(" ")) + word;
    }
    if (!line.isEmpty()) out += pad + line + u'\n';
    return out;
}

/// Rows of "  LABEL  description" with the descriptions in one column.
QString table(const QList<std::pair<QString, QString>> &rows)
{
    qsizetype column = 0;
    for (const auto &[label, text] : rows)
        column = std::max(column, label.size());
    column = std::min<qsizetype>(column + 4, 30);
    QString out;
    for (const auto &[label, text] : rows) {
        const QString head = QStringLiteral("  ") + label;
        QString body = wrap(text, column);
        if (head.size() + 2 <= column)
            body.replace(0, head.size(), head);
        else
            body.prepend(head + u'\n');
        out += body;
    }
    return out;
}

QString paragraphs(const QString &text, qsizetype indent)
{
    QStringList out;
    for (const QString &p : text.split(QStringLiteral("\n\n"), Qt::SkipEmptyParts))
        out << wrap(QString(p).replace(u'\n', u' '), indent);
    return out.join(u'\n');
}

const QString kProblems =
    QStringLiteral("problems were found: errors in a file, a file that cannot be read or written");
const QString kUsage = QStringLiteral("the command line is wrong: an unknown option, a missing "
                                      "or bad value, a missing argument");
const QString kExitStatus = QStringLiteral("0 when all went well, 1 when ") + kProblems +
                            QStringLiteral(", 2 when ") + kUsage + u'.';

/// Text for troff: backslashes escaped, minus signs as such, no line starting a request.
QString roff(QString text)
{
    text.replace(u'\\', QStringLiteral("\\e"));
    text.replace(u'-', QStringLiteral("\\-"));
    text.replace(QRegularExpression(QStringLiteral("^([.'])"), QRegularExpression::MultilineOption),
                 QStringLiteral("\\&\\1"));
    return text;
}

QString roffParagraphs(const QString &text)
{
    QStringList out;
    for (const QString &p : text.split(QStringLiteral("\n\n"), Qt::SkipEmptyParts))
        out << roff(QString(p).replace(u'\n', u' ')) + u'\n';
    return out.join(QStringLiteral(".PP\n"));
}

QString shellWords(const QStringList &words)
{
    return words.join(u' ');
}

} // namespace

QString wrapCommand(const QString &text, qsizetype first, qsizetype rest)
{
    // Wrapped as if every line were indented by `rest`, then the first one moved left.
    return wrap(text, rest).mid(rest - first);
}

QString exitStatusTable(const QString &problems)
{
    return table({{QStringLiteral("0"), QStringLiteral("all went well")},
                  {QStringLiteral("1"), problems.isEmpty() ? kProblems : problems},
                  {QStringLiteral("2"), kUsage}});
}

QString versionText()
{
    return QStringLiteral("mpml3d " MPML3D_VERSION "\n");
}

QString usageLine(const Command &c)
{
    QString line = QStringLiteral("Usage: mpml3d %1 [options]").arg(c.name);
    for (const Argument &a : c.arguments)
        line += u' ' + a.name;
    return line + u'\n';
}

QString helpText(const Command &c)
{
    QString text = usageLine(c);
    if (!c.synopsis.isEmpty())
        text += wrapCommand(QStringLiteral("mpml3d %1 %2").arg(c.name, c.synopsis), 7, 11);
    text += u'\n' + paragraphs(c.description, 0);
    QList<std::pair<QString, QString>> options;
    for (const QCommandLineOption &o : allOptions(c))
        options.append({optionLabel(o), optionDescription(o)});
    text += QStringLiteral("\nOptions:\n") + table(options);
    if (!c.arguments.isEmpty()) {
        QList<std::pair<QString, QString>> arguments;
        for (const Argument &a : c.arguments)
            arguments.append({a.name, a.description});
        text += QStringLiteral("\nArguments:\n") + table(arguments);
    }
    text += QStringLiteral("\nExit status:\n") + exitStatusTable(c.exitStatus);
    return text;
}

CommandLine::CommandLine(const Command &command) : m_command(command)
{
    m_parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    if (command.optionsEndAtFirstArgument)
        m_parser.setOptionsAfterPositionalArgumentsMode(
            QCommandLineParser::ParseAsPositionalArguments);
    for (const QCommandLineOption &o : allOptions(command))
        m_parser.addOption(o);
}

std::optional<int> CommandLine::parse(const QStringList &args)
{
    // QCommandLineParser takes the program's name first.
    if (!m_parser.parse(QStringList{QStringLiteral("mpml3d")} + args))
        return usageError(m_parser.errorText());
    if (m_parser.isSet(helpOption())) {
        writeText(stdout, helpText(m_command));
        return ExitOk;
    }
    if (m_parser.isSet(versionOption())) {
        writeText(stdout, versionText());
        return ExitOk;
    }
    if (m_command.takesDataDir && m_parser.isSet(dataDirOption())) {
        const QString dir = m_parser.value(dataDirOption());
        if (!QFileInfo(dir).isDir())
            return usageError(QStringLiteral("--data-dir takes a folder, and %1 is none").arg(dir));
        DataDirs::setOverride(dir);
    }
    return std::nullopt;
}

int CommandLine::usageError(const QString &message) const
{
    writeText(stderr, QStringLiteral("mpml3d %1: %2\n\n%3Try 'mpml3d %1 --help' for more.\n")
                          .arg(m_command.name, message, usageLine(m_command)));
    return ExitUsage;
}

QString manPage(const QList<const Command *> &commands, const QString &version)
{
    QString t;
    t += QStringLiteral(".\\\" Generated by `mpml3d help --man` from the commands' definitions.\n");
    t += QStringLiteral(".TH MPML3D 1 \"\" \"mpml3d %1\" \"User Commands\"\n").arg(version);
    t += QStringLiteral(".SH NAME\nmpml3d \\- check, run, render and inspect MPML3D "
                        "presentations\n");
    t += QStringLiteral(".SH SYNOPSIS\n.B mpml3d\n.I command\n[\\fIoptions\\fR] "
                        "[\\fIarguments\\fR]\n.br\n.B mpml3d\n.I command\n.B \\-\\-help\n"
                        ".br\n.B mpml3d \\-\\-version\n");
    t += QStringLiteral(
        ".SH DESCRIPTION\n.B mpml3d\nis the command line tool of MPML3D Studio: it checks "
        "MPML3D scripts and gesture catalogs, plays presentations headless (a trace in JSON "
        "Lines) or in a window, renders their frames, draws their plot graphs, imports "
        "characters and animations, and inspects the animation engine. The IDE is\n"
        ".BR mpml3d\\-studio (1).\n");
    t += QStringLiteral(".SH COMMANDS\n");
    for (const Command *c : commands) {
        t += QStringLiteral(".SS \"%1\"\n")
                 .arg(roff(QStringLiteral("mpml3d ") + c->name +
                           (c->synopsis.isEmpty() ? QString() : u' ' + c->synopsis)));
        t += roffParagraphs(c->description);
        for (const Argument &a : c->arguments)
            t += QStringLiteral(".TP\n.I %1\n%2\n").arg(roff(a.name), roff(a.description));
        for (const QCommandLineOption &o : c->options) {
            QStringList names;
            for (const QString &n : o.names())
                names << QStringLiteral("\\fB%1\\fR")
                             .arg(roff(
                                 (n.size() == 1 ? QStringLiteral("-") : QStringLiteral("--")) + n));
            QString label = names.join(QStringLiteral(", "));
            if (!o.valueName().isEmpty())
                label += QStringLiteral(" \\fI%1\\fR").arg(roff(o.valueName()));
            t += QStringLiteral(".TP\n%1\n%2\n").arg(label, roff(optionDescription(o)));
        }
        if (!c->exitStatus.isEmpty())
            t += QStringLiteral(".PP\nExit status 1: %1\n").arg(roff(c->exitStatus));
    }
    t += QStringLiteral(".SH OPTIONS\nEvery command takes\n.B \\-h\nor\n.B \\-\\-help\n(its "
                        "help: usage, options, arguments) and\n.B \\-\\-version\n(the version "
                        "of the tool).\n");
    QStringList withData;
    for (const Command *c : commands)
        if (c->takesDataDir) withData << roff(c->name);
    t += QStringLiteral(".TP\n\\fB\\-\\-data\\-dir\\fR \\fIdir\\fR\n") +
         roff(dataDirOption().description()) +
         QStringLiteral(" (%1)\n").arg(withData.join(QStringLiteral(", ")));
    t += QStringLiteral(
        ".SH ENVIRONMENT\n.TP\n.B MPML3D_DATA_DIR\nThe folder of the shipped data (characters, "
        "examples, documentation, schema) in place of the one found beside the program "
        "(\\fI../share/mpml3d\\-studio\\fR from its folder). The option\n.B \\-\\-data\\-dir\n"
        "of a command says the same and goes first.\n");
    t += QStringLiteral(".SH EXIT STATUS\n") + roff(kExitStatus) + u'\n';
    t += QStringLiteral(".SH FILES\n.TP\n.I /usr/share/mpml3d\\-studio\nThe shipped characters, "
                        "examples, documentation (the language reference) and XML schema.\n");
    t += QStringLiteral(".SH SEE ALSO\n.BR mpml3d\\-studio (1)\n");
    return t;
}

QString bashCompletion(const QList<const Command *> &commands)
{
    QStringList top, anim;
    for (const Command *c : commands) {
        const QStringList words = c->name.split(u' ');
        if (!top.contains(words[0])) top << words[0];
        if (words.size() == 2 && words[0] == u"anim") anim << words[1];
    }
    QString s;
    s += QStringLiteral("# bash completion for mpml3d, generated by `mpml3d help --completion` "
                        "from the commands' definitions.\n");
    s += QStringLiteral("_mpml3d()\n{\n"
                        "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
                        "    local cmd=${COMP_WORDS[1]} opts=\"\"\n"
                        "    COMPREPLY=()\n"
                        "    if [[ $COMP_CWORD -eq 1 ]]; then\n"
                        "        COMPREPLY=($(compgen -W \"%1 --help --version\" -- \"$cur\"))\n"
                        "        return\n"
                        "    fi\n"
                        "    if [[ $cmd == anim ]]; then\n"
                        "        if [[ $COMP_CWORD -eq 2 ]]; then\n"
                        "            COMPREPLY=($(compgen -W \"%2\" -- \"$cur\"))\n"
                        "            return\n"
                        "        fi\n"
                        "        cmd=\"anim ${COMP_WORDS[2]}\"\n"
                        "    fi\n"
                        "    case \"$cmd\" in\n")
             .arg(shellWords(top), shellWords(anim));
    for (const Command *c : commands) {
        QStringList opts;
        QString values;
        for (const QCommandLineOption &o : allOptions(*c)) {
            for (const QString &n : o.names())
                opts << (n.size() == 1 ? QStringLiteral("-") : QStringLiteral("--")) + n;
            if (o.valueName().isEmpty()) continue;
            const QString name = QStringLiteral("--") + o.names().back();
            QStringList words;
            for (const auto &[option, list] : c->optionValues)
                if (option == o.names().back()) words = list;
            if (!words.isEmpty())
                values += QStringLiteral("            %1) COMPREPLY=($(compgen -W \"%2\" -- "
                                         "\"$cur\")); return ;;\n")
                              .arg(name, shellWords(words));
            else if (o.valueName().contains(QStringLiteral("dir"), Qt::CaseInsensitive))
                values += QStringLiteral("            %1) COMPREPLY=($(compgen -d -- \"$cur\")); "
                                         "return ;;\n")
                              .arg(name);
            else
                values += QStringLiteral("            %1) COMPREPLY=($(compgen -f -- \"$cur\")); "
                                         "return ;;\n")
                              .arg(name);
        }
        s += QStringLiteral("    \"%1\")\n").arg(c->name);
        if (!values.isEmpty())
            s += QStringLiteral("        case \"$prev\" in\n") + values +
                 QStringLiteral("        esac\n");
        s += QStringLiteral("        opts=\"%1\" ;;\n").arg(shellWords(opts));
    }
    s += QStringLiteral("    esac\n"
                        "    if [[ $cur == -* ]]; then\n"
                        "        COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
                        "    else\n"
                        "        COMPREPLY=($(compgen -f -- \"$cur\"))\n"
                        "    fi\n"
                        "}\n"
                        "complete -o filenames -o bashdefault -F _mpml3d mpml3d\n");
    return s;
}

} // namespace mpml3d::cli
