#pragma once

#include <cstddef>
#include <iterator>
#include <memory_resource>
#include <vector>

namespace mpml3d {

/// The memory of a document's large arrays and arena: blocks of 256 KiB and more are kept
/// when freed (up to LargeBlockStats::keepLimit bytes in all, process-wide) and handed out
/// again to the next document that asks for a block of the same size class.
///
/// Why: a script of 10 MB makes some 60 MB of arrays. The C library gives blocks that
/// large back to the system when they are freed, so every parse of the script faulted
/// all those pages in again (the kernel zeroes each one), which cost a fifth of the parse.
/// The editor parses the script it shows on every pause in typing; kept blocks come back
/// already mapped. Smaller blocks are the C library's business and go straight to it.
/// Blocks of 2 MiB and more are mapped on their own and backed by transparent huge pages
/// where the system allows them, so that the first parse faults them in 2 MiB at a time.
/// Thread-safe. Built with AddressSanitizer, nothing is kept (so that it still sees a use
/// after free).
std::pmr::memory_resource *largeBlocks();

/// Whether freed blocks are kept: not under AddressSanitizer.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool largeBlocksKept = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool largeBlocksKept = false;
#else
inline constexpr bool largeBlocksKept = true;
#endif
#else
inline constexpr bool largeBlocksKept = true;
#endif

struct LargeBlockStats
{
    static constexpr size_t minBlock = size_t(256) * 1024;
    static constexpr size_t keepLimit = size_t(256) * 1024 * 1024;
    size_t kept = 0;      ///< bytes of the blocks kept now
    size_t reused = 0;    ///< blocks handed out again so far
    size_t allocated = 0; ///< blocks taken from the C library so far
};

LargeBlockStats largeBlockStats();

/// Asks the system to back the whole 2 MiB pages inside [p, p + bytes) with transparent
/// huge pages, for a large buffer that does not come from largeBlocks() (the decoded text
/// of a script), before it is first written. A hint: nothing changes where the system
/// has no such pages, and nothing is done under AddressSanitizer.
void adviseHugePages(void *p, size_t bytes);

/// Gives the kept blocks back to the C library (for a long-running process that is done
/// with large scripts for a while).
void releaseLargeBlocks();

/// A vector whose memory comes from largeBlocks(), copies included (a std::pmr::vector
/// copy would take the default resource): for the per-element arrays of the parser and
/// the validator, which are as large as the document.
template<typename T> class PooledVector : public std::pmr::vector<T>
{
    using Base = std::pmr::vector<T>;

public:
    PooledVector() : Base(largeBlocks()) {}
    explicit PooledVector(size_t n, const T &value = T()) : Base(n, value, largeBlocks()) {}
    template<std::input_iterator It> PooledVector(It b, It e) : Base(b, e, largeBlocks()) {}
    PooledVector(const PooledVector &other) : Base(other, largeBlocks()) {}
    PooledVector(PooledVector &&other) noexcept = default;
    PooledVector &operator=(const PooledVector &other) = default;
    PooledVector &operator=(PooledVector &&other) noexcept = default;
    ~PooledVector() = default;
};

} // namespace mpml3d
