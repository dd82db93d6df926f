#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d run FILE`: a presentation played headless, its trace as JSON Lines.
const Command &runCommand();
/// Runs it on the arguments after the command's name; the exit status.
int run(const QStringList &args);

} // namespace mpml3d::cli
