#pragma once

#include <QList>
#include <QString>

namespace mpml3d::formats {
struct ImportOptions;
}

/// The commands whose libraries the other commands do not need live in modules beside the
/// tool (app/CMakeLists.txt): `mpml3d check` then starts without Qt Gui, OpenGL or assimp.
/// The tool loads a module when one of its commands runs, from the folder of the tool's
/// executable (the build tree) or, installed, from the modules' folder beside it.
namespace mpml3d::cli {

struct Command;

/// The names a module exports (extern "C"), and what they take.
using ModuleVersionEntry = const char *(*)();
using ArgvCommandEntry = int (*)(int argc, char **argv);
using ImportCommandEntry = int (*)(const QString &in, const QString &outDir,
                                   const formats::ImportOptions &options);
/// A list ending in nullptr (C linkage returns no class).
using CommandsEntry = const Command *const *(*)();
inline constexpr char kModuleVersionEntry[] = "mpml3dModuleVersion";
inline constexpr char kRenderEntry[] = "mpml3dRender";
inline constexpr char kPlayEntry[] = "mpml3dPlay";
inline constexpr char kImportEntry[] = "mpml3dImport";
inline constexpr char kCommandsEntry[] = "mpml3dCommands";

/// `mpml3d render ...` (argv as main() got it): runs render() (cli/render.h) in the GUI module.
/// When the module cannot be loaded, says so on stderr (where it looked, why) and returns 1.
int renderInModule(int argc, char **argv);

/// `mpml3d play ...`, as renderInModule().
int playInModule(int argc, char **argv);

/// The definitions of the GUI module's commands (render, play) for help, the man page and
/// the completion; empty after saying on stderr why the module cannot be loaded.
QList<const Command *> guiCommands();

/// The work of `mpml3d import IN --out DIR` (its arguments already checked) in the import
/// module: imports `in` and writes the native files to `outDir`, reporting on stdout and
/// stderr; the exit status.
int importInModule(const QString &in, const QString &outDir, const formats::ImportOptions &options);

} // namespace mpml3d::cli
