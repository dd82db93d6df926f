#pragma once

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QList>
#include <QString>
#include <QStringList>

#include <optional>

/// The definitions of the tool's subcommands, one Command per subcommand in that
/// subcommand's own file: its arguments are parsed with them (QCommandLineParser), and its
/// --help, the man page and the bash completion are generated from them.
namespace mpml3d::cli {

/// The exit statuses of every command (the man page's EXIT STATUS).
enum ExitStatus : int {
    ExitOk = 0,       ///< done, nothing wrong
    ExitProblems = 1, ///< problems found: errors in a script, a file that cannot be read...
    ExitUsage = 2,    ///< the command line is wrong (an unknown option, a missing argument)
};

/// A positional argument as help shows it.
struct Argument
{
    QString name = {};        ///< "FILE", "[CATALOG]"
    QString description = {}; ///< one sentence
    /// What the shell completes for it: "file", "dir" or "" (nothing in particular).
    QString completes = QStringLiteral("file");
};

/// One subcommand: what `mpml3d NAME --help` prints and what its parser accepts.
struct Command
{
    QString name = {};        ///< as typed after `mpml3d`: "check", "anim transition"
    QString synopsis = {};    ///< the arguments after the name, e.g. "FILE... [--format text|json]"
    QString summary = {};     ///< one line for `mpml3d help`
    QString description = {}; ///< what it does; paragraphs separated by an empty line
    QList<QCommandLineOption> options = {};
    QList<Argument> arguments = {};
    /// Options after the first positional argument are positional too (`anim weights`
    /// takes negative adverb values such as -0.5).
    bool optionsEndAtFirstArgument = false;
    /// What the exit status says beyond the common meaning, e.g. "1 when a file has errors".
    QString exitStatus = {};
    /// The command reads shipped data (characters): it takes --data-dir DIR, which
    /// CommandLine::parse() applies (DataDirs::setOverride()).
    bool takesDataDir = false;
    /// The shell completes these words for the option named (values of an option).
    QList<std::pair<QString, QStringList>> optionValues = {};
};

/// `mpml3d NAME --help`: usage, description, options and arguments, exit status.
QString helpText(const Command &command);

/// The usage line alone ("Usage: mpml3d graph [options] FILE").
QString usageLine(const Command &command);

/// Parses the arguments of one command against its definition.
class CommandLine
{
public:
    explicit CommandLine(const Command &command);

    /// Parses `args` (those after the command's name). nullopt when the command goes on;
    /// otherwise the status to exit with at once: 0 after writing --help or --version to
    /// stdout, 2 after writing what is wrong and the usage to stderr.
    std::optional<int> parse(const QStringList &args);

    /// Writes "mpml3d NAME: message", the usage line and where help is to stderr; returns 2.
    int usageError(const QString &message) const;

    bool isSet(const QString &name) const { return m_parser.isSet(name); }
    QString value(const QString &name) const { return m_parser.value(name); }
    QStringList values(const QString &name) const { return m_parser.values(name); }
    QStringList positionalArguments() const { return m_parser.positionalArguments(); }

private:
    const Command &m_command;
    QCommandLineParser m_parser;
};

/// A man page (troff, section 1) of the tool: the commands in order, with their options,
/// the environment and the exit statuses.
QString manPage(const QList<const Command *> &commands, const QString &version);

/// A bash completion script for `mpml3d`: commands, their options and option values.
QString bashCompletion(const QList<const Command *> &commands);

/// `text` wrapped at 79 columns, the first line indented by `first` spaces, the others by
/// `rest`.
QString wrapCommand(const QString &text, qsizetype first, qsizetype rest);

/// The rows "0 all went well", "1 <problems or what problems found means>", "2 ...usage".
QString exitStatusTable(const QString &problems);

/// The version line of `--version` ("mpml3d 0.1.0").
QString versionText();

} // namespace mpml3d::cli
