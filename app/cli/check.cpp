// `mpml3d check`: the diagnostics of scripts and gesture catalogs, as text or JSON.
#include "check.h"

#include "presentation.h"

#include "formats/catalogcheck.h"
#include "formats/readfile.h"
#include "formats/resourcecache.h"
#include "mpml/catalogdiagnostics.h"
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/resources.h"
#include "mpml/validator.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>

#include <cstdio>

namespace mpml3d::cli {

namespace {

/// Holds `document` until the process ends, in place of the one held before (freed now,
/// so that the next file's parse reuses its memory). Freeing the document of a large
/// script costs a few percent of its check, where the system takes all the memory back
/// at once when the process ends. Held from a global that is never destroyed, so that a
/// leak checker sees it held, not lost.
void keepUntilExit(std::shared_ptr<const Document> document)
{
    static auto *held = new std::shared_ptr<const Document>;
    *held = std::move(document);
}

/// Whether the file at `path` is a gestures file (a <Gestures> root, found in its first
/// 64 KiB) rather than a script.
bool isCatalogFile(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) && formats::isCatalogXml(f.read(64 * 1024));
}

/// A gestures file's catalog checks, as `check` reports them.
CheckResult checkCatalog(const QString &path)
{
    CheckResult r;
    const formats::FileRead read = formats::readFileBounded(path, ParseLimits().maxBytes);
    if (!read.ok()) { // the script path says what is wrong with the file
        return Validator().check(Parser().parseFile(path), ValidatorOptions{});
    }
    const CatalogCheck c =
        checkCatalogText(QString::fromUtf8(read.bytes), path, formats::catalogFilesBeside(path));
    r.document = c.document;
    r.diagnostics = c.diagnostics;
    r.omitted = c.omitted;
    return r;
}

} // namespace

const Command &checkCommand()
{
    static const Command c{
        .name = QStringLiteral("check"),
        .synopsis = QStringLiteral("FILE... [--format text|json]"),
        .summary = QStringLiteral("check scripts and gesture catalogs"),
        .description = QStringLiteral(
            "Checks MPML3D scripts and gesture catalogs (a file whose root is <Gestures>) "
            "and prints their diagnostics: errors and warnings with file, line and column, "
            "what is wrong and how to fix it. Text goes to stdout in compiler style with a "
            "summary on stderr; json prints one array of every file's diagnostics."),
        .options = {QCommandLineOption(QStringLiteral("format"), QStringLiteral("text or json."),
                                       QStringLiteral("format"), QStringLiteral("text"))},
        .arguments = {{QStringLiteral("FILE..."), QStringLiteral("the scripts and catalogs")}},
        .exitStatus = QStringLiteral("any file has an error."),
        .takesDataDir = true,
        .optionValues = {{QStringLiteral("format"),
                          {QStringLiteral("text"), QStringLiteral("json")}}},
    };
    return c;
}

int check(const QStringList &args)
{
    CommandLine line(checkCommand());
    if (const auto status = line.parse(args)) return *status;
    const QString format = line.value(QStringLiteral("format"));
    const QStringList files = line.positionalArguments();
    if (format != u"text" && format != u"json")
        return line.usageError(QStringLiteral("--format takes text or json, not '%1'").arg(format));
    if (files.isEmpty()) return line.usageError(QStringLiteral("check needs at least one file"));
    const ResourceLocator resources;
    // One cache for the run: files named twice (two humans of one character, several
    // scripts) are read once. Nothing changes under a one-shot command: no watching.
    formats::ResourceCache cache;
    cache.setWatching(false);
    bool errors = false;
    int errorCount = 0, warningCount = 0;
    QJsonArray all;
    for (const QString &file : files) {
        ValidatorOptions checking;
        checking.resources = &resources;
        checking.cache = &cache;
        checking.plot = false; // only the diagnostics are reported
        CheckResult r = isCatalogFile(file) ? checkCatalog(file)
                                            : Validator().check(Parser().parseFile(file), checking);
        errors = errors || hasErrors(r.diagnostics);
        errorCount += int(r.count(Severity::Error));
        warningCount += int(r.count(Severity::Warning));
        if (format == u"json") {
            const QJsonArray part =
                QJsonDocument::fromJson(formatDiagnosticsJson(file, r.diagnostics)).array();
            for (const QJsonValue &v : part)
                all.append(v);
        } else {
            writeText(stdout, formatDiagnosticsText(file, r.diagnostics));
        }
        keepUntilExit(std::move(r.document));
    }
    if (format == u"json") {
        const QByteArray json = QJsonDocument(all).toJson(QJsonDocument::Indented);
        std::fwrite(json.constData(), 1, size_t(json.size()), stdout);
        std::fflush(stdout);
    } else {
        writeText(stderr, QStringLiteral("%1 file%2 checked: %3 error%4, %5 warning%6\n")
                              .arg(files.size())
                              .arg(files.size() == 1 ? "" : "s")
                              .arg(errorCount)
                              .arg(errorCount == 1 ? "" : "s")
                              .arg(warningCount)
                              .arg(warningCount == 1 ? "" : "s"));
    }
    return errors ? ExitProblems : ExitOk;
}

} // namespace mpml3d::cli
