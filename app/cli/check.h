#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d check FILE...`: the diagnostics of scripts and gesture catalogs.
const Command &checkCommand();
/// Runs it on the arguments after the command's name; the exit status.
int check(const QStringList &args);

} // namespace mpml3d::cli
