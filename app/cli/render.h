#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d render FILE [--input IN] --at T1,T2,... --out DIR [--size WxH]`: runs the
/// presentation headless and writes the frames at those times as PNG. Creates its own
/// QGuiApplication (so it is called before any other application object exists).
int render(int argc, char **argv);
/// Its definition (options, help).
const Command &renderCommand();

} // namespace mpml3d::cli
