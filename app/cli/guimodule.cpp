// The GUI module of the tool: `mpml3d render` and `mpml3d play` (cli/modules.h).
#include "modules.h"
#include "play.h"
#include "render.h"

#include <type_traits>

extern "C" {

Q_DECL_EXPORT const char *mpml3dModuleVersion()
{
    return MPML3D_VERSION;
}

Q_DECL_EXPORT int mpml3dRender(int argc, char **argv)
{
    return mpml3d::cli::render(argc, argv);
}

Q_DECL_EXPORT int mpml3dPlay(int argc, char **argv)
{
    return mpml3d::cli::play(argc, argv);
}

Q_DECL_EXPORT const mpml3d::cli::Command *const *mpml3dCommands()
{
    static const mpml3d::cli::Command *const commands[] = {&mpml3d::cli::renderCommand(),
                                                           &mpml3d::cli::playCommand(), nullptr};
    return commands;
}

} // extern "C"

// The entries have the types the tool calls them by.
static_assert(std::is_same_v<decltype(&mpml3dRender), mpml3d::cli::ArgvCommandEntry>);
static_assert(std::is_same_v<decltype(&mpml3dPlay), mpml3d::cli::ArgvCommandEntry>);
static_assert(std::is_same_v<decltype(&mpml3dCommands), mpml3d::cli::CommandsEntry>);
static_assert(std::is_same_v<decltype(&mpml3dModuleVersion), mpml3d::cli::ModuleVersionEntry>);
