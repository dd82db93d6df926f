#pragma once

namespace mpml3d::cli {

/// `mpml3d play FILE [--input IN] [--speed S]`: a window with the viewport and transport
/// controls that plays the presentation in real time (thesis 6.3.2, the MPML3D Player).
int play(int argc, char **argv);

} // namespace mpml3d::cli
