#pragma once

// Internal: work for the second core (the parser's second part, the validator's second
// half of the references).

#include <condition_variable>
#include <functional>
#include <mutex>

namespace mpml3d::detail {

/// Runs `job` on another thread: the process's reader thread when it is free, else a
/// thread of its own. False when no thread could be had.
bool runElsewhere(std::function<void()> job);

/// Raised once by one thread, waited for by another.
class Signal
{
public:
    /// The last touch of the signal by the raising thread: the waiter may destroy it then.
    void raise()
    {
        std::lock_guard lock(m_mutex);
        m_raised = true;
        m_changed.notify_all();
    }
    void wait()
    {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [this] { return m_raised; });
    }

private:
    std::mutex m_mutex;
    std::condition_variable m_changed;
    bool m_raised = false;
};

} // namespace mpml3d::detail
