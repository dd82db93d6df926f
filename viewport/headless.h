#pragma once

#include <QString>

namespace mpml3d::viewport {

/// An X display for offscreen rendering on a machine that has none. Qt's OpenGL contexts
/// need a window system (Mesa's llvmpipe renders through GLX); without DISPLAY,
/// WAYLAND_DISPLAY or QT_QPA_PLATFORM, ensure() starts a private Xvfb (the `xvfb` package)
/// and points DISPLAY at it; it ends with this object (or with the process). Call it
/// before the QGuiApplication is made.
class HeadlessDisplay
{
public:
    HeadlessDisplay() = default;
    ~HeadlessDisplay();
    HeadlessDisplay(const HeadlessDisplay &) = delete;
    HeadlessDisplay &operator=(const HeadlessDisplay &) = delete;

    /// True if there is a display to use (the one there was, or a private one).
    bool ensure(QString *error);
    /// Whether ensure() had to start Xvfb.
    bool started() const { return m_pid > 0; }

private:
    long m_pid = 0;
};

} // namespace mpml3d::viewport
