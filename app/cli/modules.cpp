#include "modules.h"

#include "presentation.h"

#include <QDir>
#include <QFileInfo>
#include <QLibrary>
#include <QStringList>

#include <cstdio>

namespace mpml3d::cli {

namespace {

/// The entry `symbol` of the module `fileName`, loaded for the rest of the process; nullptr
/// after writing to stderr why it could not be had (as `mpml3d COMMAND: ...`).
QFunctionPointer moduleEntry(const char *command, const char *fileName, const char *symbol)
{
    const auto fail = [command](const QString &message) -> QFunctionPointer {
        writeText(stderr,
                  QStringLiteral("mpml3d %1: %2\n").arg(QLatin1StringView(command), message));
        return nullptr;
    };
    // The executable's own folder, links resolved: no QCoreApplication exists yet (render
    // and play create their own application object).
    const QString binDir = QFileInfo(QStringLiteral("/proc/self/exe")).canonicalPath();
    QStringList tried;
    for (const QString &dir :
         {binDir, QDir::cleanPath(binDir + u'/' + MPML3D_MODULE_DIR_FROM_BIN)}) {
        const QString path = QDir(dir).filePath(QString::fromUtf8(fileName));
        if (!QFileInfo(path).isFile()) {
            tried << path;
            continue;
        }
        QLibrary library(path);
        // Kept mapped until the process ends (RTLD_NODELETE): Qt unloads libraries at exit,
        // and what the module's globals hold (the speech worker, caches) must stay theirs
        // rather than turn into leaks of an unmapped module.
        library.setLoadHints(QLibrary::PreventUnloadHint);
        if (!library.load())
            return fail(QStringLiteral("cannot load %1: %2").arg(path, library.errorString()));
        const auto version =
            reinterpret_cast<ModuleVersionEntry>(library.resolve(kModuleVersionEntry));
        if (!version || qstrcmp(version(), MPML3D_VERSION) != 0)
            return fail(QStringLiteral("%1 is not the module of mpml3d %2; reinstall mpml3d")
                            .arg(path, QStringLiteral(MPML3D_VERSION)));
        if (const QFunctionPointer entry = library.resolve(symbol)) return entry;
        return fail(QStringLiteral("%1 has no %2: %3")
                        .arg(path, QLatin1StringView(symbol), library.errorString()));
    }
    return fail(QStringLiteral("cannot find its module %1 (looked for %2); reinstall mpml3d")
                    .arg(QString::fromUtf8(fileName), tried.join(QStringLiteral(" and "))));
}

int runArgvCommand(const char *command, const char *fileName, const char *symbol, int argc,
                   char **argv)
{
    const auto entry = reinterpret_cast<ArgvCommandEntry>(moduleEntry(command, fileName, symbol));
    return entry ? entry(argc, argv) : 1;
}

} // namespace

int renderInModule(int argc, char **argv)
{
    return runArgvCommand("render", MPML3D_GUI_MODULE, kRenderEntry, argc, argv);
}

int playInModule(int argc, char **argv)
{
    return runArgvCommand("play", MPML3D_GUI_MODULE, kPlayEntry, argc, argv);
}

QList<const Command *> guiCommands()
{
    const auto entry =
        reinterpret_cast<CommandsEntry>(moduleEntry("help", MPML3D_GUI_MODULE, kCommandsEntry));
    QList<const Command *> commands;
    for (const Command *const *c = entry ? entry() : nullptr; c && *c; ++c)
        commands << *c;
    return commands;
}

int importInModule(const QString &in, const QString &outDir, const formats::ImportOptions &options)
{
    const auto entry = reinterpret_cast<ImportCommandEntry>(
        moduleEntry("import", MPML3D_IMPORT_MODULE, kImportEntry));
    return entry ? entry(in, outDir, options) : 1;
}

} // namespace mpml3d::cli
