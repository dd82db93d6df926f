#include "largeblocks.h"

#include <array>
#include <bit>
#include <mutex>
#include <new>
#include <vector>

namespace mpml3d {

namespace {

/// Blocks by size class: a power of two from LargeBlockStats::minBlock up. A request is
/// rounded up to its class, so that the block freed by one parse fits the same request
/// of the next; the pages of a block that a request leaves untouched are never mapped.
class LargeBlockPool final : public std::pmr::memory_resource
{
public:
    LargeBlockStats stats()
    {
        std::lock_guard lock(m_mutex);
        return m_stats;
    }

    void release()
    {
        std::vector<void *> blocks;
        {
            std::lock_guard lock(m_mutex);
            for (size_t c = 0; c < m_free.size(); ++c) {
                blocks.insert(blocks.end(), m_free[c].begin(), m_free[c].end());
                m_free[c].clear();
            }
            m_stats.kept = 0;
        }
        // Unsized: clang has no sized delete unless asked for it (-fsized-deallocation).
        for (void *p : blocks)
            ::operator delete(p);
    }

private:
    static constexpr size_t kMinShift = std::countr_zero(LargeBlockStats::minBlock);

    static bool pooled(size_t bytes, size_t alignment)
    {
        return bytes >= LargeBlockStats::minBlock &&
               alignment <= __STDCPP_DEFAULT_NEW_ALIGNMENT__ && bytes <= (size_t(1) << 40);
    }
    static size_t sizeClass(size_t bytes) { return size_t(std::bit_width(bytes - 1)) - kMinShift; }
    static size_t classBytes(size_t c) { return size_t(1) << (c + kMinShift); }

    void *do_allocate(size_t bytes, size_t alignment) override
    {
        if (!pooled(bytes, alignment)) return ::operator new(bytes, std::align_val_t(alignment));
        const size_t c = sizeClass(bytes);
        {
            std::lock_guard lock(m_mutex);
            if (c < m_free.size() && !m_free[c].empty()) {
                void *p = m_free[c].back();
                m_free[c].pop_back();
                m_stats.kept -= classBytes(c);
                ++m_stats.reused;
                return p;
            }
            ++m_stats.allocated;
        }
        return ::operator new(classBytes(c));
    }

    void do_deallocate(void *p, size_t bytes, size_t alignment) override
    {
        if (!pooled(bytes, alignment)) {
            ::operator delete(p, std::align_val_t(alignment));
            return;
        }
        const size_t c = sizeClass(bytes);
        if (largeBlocksKept && c < m_free.size()) {
            std::lock_guard lock(m_mutex);
            if (m_stats.kept + classBytes(c) <= LargeBlockStats::keepLimit) {
                m_free[c].push_back(p);
                m_stats.kept += classBytes(c);
                return;
            }
        }
        ::operator delete(p);
    }

    bool do_is_equal(const std::pmr::memory_resource &other) const noexcept override
    {
        return this == &other;
    }

    std::mutex m_mutex;
    std::array<std::vector<void *>, 24> m_free; ///< 256 KiB to 2 TiB
    LargeBlockStats m_stats;
};

LargeBlockPool &pool()
{
    // Never destroyed: documents may outlive static destruction order.
    static LargeBlockPool *p = new LargeBlockPool;
    return *p;
}

} // namespace

std::pmr::memory_resource *largeBlocks()
{
    return &pool();
}

LargeBlockStats largeBlockStats()
{
    return pool().stats();
}

void releaseLargeBlocks()
{
    pool().release();
}

} // namespace mpml3d
