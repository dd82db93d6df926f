#pragma once

#include <QStringList>

namespace mpml3d::cli {

/// `mpml3d anim weights|sample|transition|trigger ...`; returns the exit status.
int anim(const QStringList &args);

} // namespace mpml3d::cli
