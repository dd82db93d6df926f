#pragma once

// How long a test waits for an event before it calls the event missing. A passing test goes
// on as soon as the event arrives, so these limits only bound how long a failing one takes:
// they are generous enough for a machine that runs the suite under ASan while another build
// loads every core. Tests wait for events with them (QTRY_*_WITH_TIMEOUT, QSignalSpy::wait,
// QProcess::waitForFinished), never for a fixed time.
namespace mpml3d::test {

/// An event inside this process: a validation, a file watcher's notice, a signal.
inline constexpr int kEventTimeoutMs = 60000;
/// A child process (the command line tool, a second instance of the test) to finish.
inline constexpr int kProcessTimeoutMs = 300000;

} // namespace mpml3d::test
