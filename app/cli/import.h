#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d import IN --out DIR`: a character or animation into native files (the work is
/// done in the import module, cli/modules.h).
const Command &importCommand();
/// Runs it on the arguments after the command's name; the exit status.
int import(const QStringList &args);

} // namespace mpml3d::cli
