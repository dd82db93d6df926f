// `mpml3d import`: its arguments; the work is done in the import module (assimp).
#include "import.h"

#include "modules.h"
#include "options.h"

#include "formats/importer.h"

namespace mpml3d::cli {

const Command &importCommand()
{
    static const Command c{
        .name = QStringLiteral("import"),
        .synopsis = QStringLiteral("IN --out DIR [--scale S]"),
        .summary = QStringLiteral("import a character or animation into native files"),
        .description = QStringLiteral(
            "Imports a character or an animation (BVH, glTF, FBX, Collada and the other "
            "formats assimp reads) and writes it as native model, mesh and animation files "
            "into DIR, with a line per file written."),
        .options =
            {
                QCommandLineOption(QStringLiteral("out"),
                                   QStringLiteral("The folder the native files go to."),
                                   QStringLiteral("dir")),
                QCommandLineOption(QStringLiteral("scale"),
                                   QStringLiteral("A factor on lengths (0.01 for centimetres "
                                                  "to metres)."),
                                   QStringLiteral("s"), QStringLiteral("1")),
            },
        .arguments = {{QStringLiteral("IN"), QStringLiteral("the file to import")}},
        .exitStatus = QStringLiteral("the file cannot be imported or written."),
    };
    return c;
}

int import(const QStringList &args)
{
    CommandLine line(importCommand());
    if (const auto status = line.parse(args)) return *status;
    formats::ImportOptions options;
    if (line.isSet(QStringLiteral("scale"))) {
        QString error;
        const auto scale =
            parseNumberOption(u"--scale", line.value(QStringLiteral("scale")),
                              {0, 1e6, true, false, "the scale factor of the import"}, error);
        if (!scale) return line.usageError(error);
        options.scale = float(*scale);
    }
    const QStringList in = line.positionalArguments();
    const QString outDir = line.value(QStringLiteral("out"));
    if (in.size() != 1 || outDir.isEmpty())
        return line.usageError(QStringLiteral("import needs a file and --out DIR"));
    return importInModule(in.front(), outDir, options);
}

} // namespace mpml3d::cli
