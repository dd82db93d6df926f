#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// `mpml3d anim weights|sample|transition|trigger ...`; returns the exit status.
int anim(const QStringList &args);
/// The definitions of its commands (weights, sample, transition, trigger).
QList<const Command *> animCommands();

} // namespace mpml3d::cli
