#include <runtime/memory_policy.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace msk::runtime {

bool keep_freed_memory() noexcept {
#if defined(__GLIBC__)
  // A fixed mmap threshold also stops glibc from moving it (and the trim threshold) itself.
  return ::mallopt(M_TRIM_THRESHOLD, static_cast<int>(kKeptFreeBytes)) == 1 &&
         ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(kOwnMappingBytes)) == 1;
#else
  return false;
#endif
}

}  // namespace msk::runtime
