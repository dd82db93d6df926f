#pragma once

// Internal: work for the second core (the parser's second part, the validator's walk and
// its check of half of the elements, taking a document apart).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace mpml3d::detail {

/// Runs `job` on another thread: the process's reader thread when it is free, else a
/// thread of its own. False when no thread could be had.
bool runElsewhere(std::function<void()> job);

/// Whether work may go to a second core: as ParseLimits::cores or ValidatorOptions::cores
/// say (1: no, 2: yes), or where they say 0, whether the machine has more than one.
inline bool secondCore(int cores)
{
    return cores > 0 ? cores > 1 : std::thread::hardware_concurrency() > 1;
}

/// Spins until `flag` is set or `limit` has passed; whether it is set.
inline bool spinUntil(const std::atomic<bool> &flag, std::chrono::microseconds limit)
{
    const auto until = std::chrono::steady_clock::now() + limit;
    for (int i = 1; !flag.load(std::memory_order_acquire); ++i) {
        if (i % 64 == 0 && std::chrono::steady_clock::now() > until) return false;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#else
        std::this_thread::yield();
#endif
    }
    return true;
}

/// Raised once by one thread, waited for by another.
class Signal
{
public:
    /// The last touch of the signal by the raising thread: the waiter may destroy it then.
    void raise()
    {
        std::lock_guard lock(m_mutex);
        m_raised.store(true, std::memory_order_release);
        m_changed.notify_all();
    }
    void wait()
    {
        // The other core is usually about done by the time this one waits: spinning a
        // while saves being put to sleep and woken, which takes 30 to 100 microseconds in
        // a virtual machine (up to a twentieth of the time of a 100 KB parse). Measured
        // against spinning 50 microseconds: 100 KB parses 9 % faster, 1 MB 5 %.
        spinUntil(m_raised, std::chrono::microseconds(1000));
        // Also when the flag was seen spinning: the raiser lets go of the mutex before
        // the signal may be destroyed.
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [this] { return m_raised.load(std::memory_order_relaxed); });
    }

private:
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::atomic<bool> m_raised{false};
};

/// Runs `elsewhere` on another thread and `here` on this one, and returns when both are
/// done; without another thread, runs `here` and then `elsewhere` on this one.
inline void inParallel(const std::function<void()> &elsewhere, const std::function<void()> &here)
{
    Signal done;
    if (!runElsewhere([&elsewhere, &done] {
            elsewhere();
            done.raise();
        })) {
        here();
        elsewhere();
        return;
    }
    here();
    done.wait();
}

} // namespace mpml3d::detail
