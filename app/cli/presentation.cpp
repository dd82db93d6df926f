#include "presentation.h"

#include "mpml/diagnostic.h"
#include "mpml/resources.h"
#include "mpml/validator.h"

#include <cstdio>

namespace mpml3d::cli {

void writeText(FILE *f, const QString &text)
{
    // All of it: diagnostics quote the file, and a NUL byte there ends a C string.
    const QByteArray bytes = text.toUtf8();
    std::fwrite(bytes.constData(), 1, size_t(bytes.size()), f);
    std::fflush(f);
}

std::unique_ptr<player::Player> loadPresentation(const QString &file, const QString &input,
                                                 player::Player::Options options,
                                                 const ResourceLocator &resources)
{
    const CheckResult r = checkFile(file, &resources, options.cache);
    if (hasErrors(r.diagnostics)) {
        writeText(stderr, formatDiagnosticsText(file, r.diagnostics));
        return nullptr;
    }
    options.resources = &resources;
    auto p = std::make_unique<player::Player>(r.plot, options);
    if (!input.isEmpty()) {
        player::InputScript in;
        Diagnostics d;
        if (!player::InputScript::loadChecked(input, *r.document, in, d)) {
            writeText(stderr, formatDiagnosticsText(input, d));
            return nullptr;
        }
        p->setInput(in);
    }
    return p;
}

} // namespace mpml3d::cli
