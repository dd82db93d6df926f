#pragma once

#include "cli/command.h"

namespace mpml3d::cli {

/// Every command of the tool in the order help lists them (render and play from the GUI
/// module: left out, after a message on stderr, when it cannot be loaded).
QList<const Command *> allCommands();

/// `mpml3d help [COMMAND] [--man | --completion]`: the list of commands, one command's
/// help, the man page or the bash completion script, on stdout.
int help(const QStringList &args);

/// The list of commands to stderr after `message`, for a command line without a known
/// command; returns 2.
int unknownCommand(const QString &message);

/// `mpml3d schema`, `mpml3d reference` and `mpml3d paths` (where the shipped data is found).
int schema(const QStringList &args);
int reference(const QStringList &args);
int paths(const QStringList &args);

} // namespace mpml3d::cli
