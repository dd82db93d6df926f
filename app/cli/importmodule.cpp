// The import module of the tool: the work of `mpml3d import`, by assimp (cli/modules.h).
#include "modules.h"
#include "presentation.h"

#include "formats/importer.h"

#include <cstdio>
#include <type_traits>

using namespace mpml3d;

extern "C" {

Q_DECL_EXPORT const char *mpml3dModuleVersion()
{
    return MPML3D_VERSION;
}

Q_DECL_EXPORT int mpml3dImport(const QString &in, const QString &outDir,
                               const formats::ImportOptions &options)
{
    formats::ImportResult result;
    formats::FormatErrors errors;
    QStringList written;
    if (!formats::importScene(in, result, errors, options) ||
        !formats::writeImport(result, outDir, errors, &written)) {
        for (const formats::FormatError &e : errors)
            cli::writeText(stderr, e.toString() + u'\n');
        return 1;
    }
    for (const QString &w : result.warnings)
        cli::writeText(stderr, QStringLiteral("%1: warning: %2\n").arg(in, w));
    cli::writeText(stdout, QStringLiteral("%1: %2 joints, %3 meshes, %4 clips\n")
                               .arg(in)
                               .arg(result.model.skeleton.size())
                               .arg(result.model.meshes.size())
                               .arg(result.clips.size()));
    for (const QString &f : written)
        cli::writeText(stdout, QStringLiteral("wrote %1\n").arg(f));
    return 0;
}

} // extern "C"

static_assert(std::is_same_v<decltype(&mpml3dImport), cli::ImportCommandEntry>);
static_assert(std::is_same_v<decltype(&mpml3dModuleVersion), cli::ModuleVersionEntry>);
