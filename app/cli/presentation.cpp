#include "presentation.h"

#include "mpml/diagnostic.h"
#include "mpml/resources.h"
#include "mpml/validator.h"

#include <cstdio>

namespace mpml3d::cli {

std::unique_ptr<player::Player> loadPresentation(const QString &file, const QString &input,
                                                 player::Player::Options options,
                                                 const ResourceLocator &resources)
{
    const CheckResult r = checkFile(file, &resources);
    if (hasErrors(r.diagnostics)) {
        std::fputs(formatDiagnosticsText(file, r.diagnostics).toUtf8().constData(), stderr);
        return nullptr;
    }
    options.resources = &resources;
    auto p = std::make_unique<player::Player>(r.document, options);
    if (!input.isEmpty()) {
        player::InputScript in;
        Diagnostics d;
        if (!player::InputScript::loadChecked(input, *r.document, in, d)) {
            std::fputs(formatDiagnosticsText(input, d).toUtf8().constData(), stderr);
            return nullptr;
        }
        p->setInput(in);
    }
    return p;
}

} // namespace mpml3d::cli
