#include "largeblocks.h"

#include <array>
#include <bit>
#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mpml3d {

namespace {

/// Blocks of this size and more are mapped on their own, aligned to it, and backed by
/// transparent huge pages where the system allows them (madvise mode included): the
/// kernel then faults in and zeroes 2 MiB at a time rather than 4 KiB. The arrays of a
/// 10 MB script took some 20,000 page faults, most of the kernel's share of a parse.
constexpr size_t kHugePage = size_t(2) * 1024 * 1024;

bool mapsOwnBlocks(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    return largeBlocksKept && bytes >= kHugePage; // not under AddressSanitizer
#else
    (void)bytes;
    return false;
#endif
}

/// A block of `bytes` (a power of two, LargeBlockStats::minBlock or more).
void *newBlock(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (mapsOwnBlocks(bytes)) {
        // Map one huge page more than asked, and give back what lies outside the aligned
        // block.
        const size_t mapped = bytes + kHugePage;
        void *p = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        const auto at = reinterpret_cast<uintptr_t>(p);
        const uintptr_t aligned = (at + kHugePage - 1) & ~uintptr_t(kHugePage - 1);
        if (aligned > at) munmap(p, aligned - at);
        if (const uintptr_t end = at + mapped; end > aligned + bytes)
            munmap(reinterpret_cast<void *>(aligned + bytes), end - aligned - bytes);
        void *block = reinterpret_cast<void *>(aligned);
        madvise(block, bytes, MADV_HUGEPAGE); // a hint: without it the block still works
        return block;
    }
#endif
    return ::operator new(bytes);
}

void deleteBlock(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (mapsOwnBlocks(bytes)) {
        munmap(p, bytes);
        return;
    }
#endif
    (void)bytes;
    // Unsized: clang has no sized delete unless asked for it (-fsized-deallocation).
    ::operator delete(p);
}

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
        std::vector<std::pair<void *, size_t>> blocks;
        {
            std::lock_guard lock(m_mutex);
            for (size_t c = 0; c < m_free.size(); ++c) {
                for (void *p : m_free[c])
                    blocks.emplace_back(p, classBytes(c));
                m_free[c].clear();
            }
            m_stats.kept = 0;
        }
        for (const auto &[p, bytes] : blocks)
            deleteBlock(p, bytes);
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
        return newBlock(classBytes(c));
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
        deleteBlock(p, classBytes(c));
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

void adviseHugePages(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const auto at = reinterpret_cast<uintptr_t>(p);
    const uintptr_t begin = (at + kHugePage - 1) & ~uintptr_t(kHugePage - 1);
    const uintptr_t end = (at + bytes) & ~uintptr_t(kHugePage - 1);
    if (largeBlocksKept && end > begin)
        madvise(reinterpret_cast<void *>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

} // namespace mpml3d
