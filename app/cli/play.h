#pragma once

#include "cli/command.h"

class QApplication;

namespace mpml3d::cli {

/// `mpml3d play FILE [--input IN] [--speed S] [--overlays LIST]`: the player window (thesis
/// 6.3, the MPML3D Player) with the viewport and transport controls, in real time.
int play(int argc, char **argv);

/// The player window for the arguments after the command name (`mpml3d-studio --play`).
int playWindow(QApplication &app, const QStringList &args);

/// Its definition (options, help).
const Command &playCommand();

} // namespace mpml3d::cli
