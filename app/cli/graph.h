#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d graph FILE [--format dot|svg|json]`: the plot graph of a script (issue 18), the
/// same the studio's graph view draws, on stdout. `args` are those after the command
/// name. Returns the exit status: 0, or 1 when the script has errors (its graph is still
/// printed, with broken edges for what does not resolve, and the diagnostics go to stderr)
/// or when svg cannot be made; 2 for bad arguments.
int graph(const QStringList &args);
/// Its definition (options, help).
const Command &graphCommand();

} // namespace mpml3d::cli
