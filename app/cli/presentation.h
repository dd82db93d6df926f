#pragma once

#include "player/player.h"

#include <memory>

namespace mpml3d {
class ResourceLocator;
}

namespace mpml3d::cli {

/// Checks a presentation and its input file (empty: none) and builds its player. On an
/// error, writes the diagnostics to stderr in compiler style and returns nullptr.
std::unique_ptr<player::Player> loadPresentation(const QString &file, const QString &input,
                                                 player::Player::Options options,
                                                 const ResourceLocator &resources);

} // namespace mpml3d::cli
