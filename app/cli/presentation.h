#pragma once

#include "player/player.h"

#include <cstdio>
#include <memory>

namespace mpml3d {
class ResourceLocator;
}

namespace mpml3d::cli {

/// Writes `text` to `f` as UTF-8, every character of it (NULs included), and flushes.
void writeText(FILE *f, const QString &text);

/// Checks a presentation and its input file (empty: none) and builds its player. On an
/// error, writes the diagnostics to stderr in compiler style and returns nullptr.
std::unique_ptr<player::Player> loadPresentation(const QString &file, const QString &input,
                                                 player::Player::Options options,
                                                 const ResourceLocator &resources);

} // namespace mpml3d::cli
