#pragma once
/// \file How a node's allocator hands memory back to the kernel. glibc returns the free top of
/// a heap as soon as it exceeds 128 KiB and maps every block above a threshold on its own, and
/// a worker thread's arena is trimmed back on every such free: each later decomposition or
/// deformation then faults its pages in afresh. In the virtual machines the pipeline runs on a
/// page fault costs several microseconds (the LHDL gluteus maximus's signed distance, 1.5 ms on
/// the main thread, took 9.5 ms on a fresh thread, nearly all of it first touches of its own
/// heap), so a node whose workers allocate per job keeps freed memory for reuse.

#include <cstddef>

namespace msk::runtime {

/// The free memory a heap may keep at its top before it is returned to the kernel.
constexpr std::size_t kKeptFreeBytes = std::size_t{64} << 20;
/// Blocks at least this large are mapped on their own (glibc's largest dynamic threshold).
constexpr std::size_t kOwnMappingBytes = std::size_t{32} << 20;

/// Sets the process's allocator to keep freed memory (kKeptFreeBytes, kOwnMappingBytes). Call
/// it first thing in main(), before any thread starts. Returns false, changing nothing more,
/// when the C library refuses or is not glibc; never throws.
bool keep_freed_memory() noexcept;

}  // namespace msk::runtime
