#pragma once
// What the generated wire_cyclone.cpp provides per topic type: the idlc descriptor and
// conversions between msk::wire structs and idlc C structs.
#include <dds/dds.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace bus::detail {

/// Scratch memory for the C arrays a write needs (sequences of structs, strings, bools);
/// bulk arrays of primitives are aliased, not copied. Freed with the arena.
class CycloneArena {
 public:
  /// Zero-initialised storage for n elements of T (nullptr when n == 0).
  template <class T>
  T* array(size_t n) {
    if (n == 0) return nullptr;
    const size_t words = (n * sizeof(T) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    blocks_.push_back(std::make_unique<std::max_align_t[]>(words));
    return reinterpret_cast<T*>(blocks_.back().get());
  }

 private:
  std::vector<std::unique_ptr<std::max_align_t[]>> blocks_;
};

struct CycloneTypeOps {
  const dds_topic_descriptor_t* descriptor;
  size_t c_sample_size;
  /// Fills the zeroed C sample from the application sample; the C sample aliases the
  /// application sample's memory and the arena's, so it must not outlive either.
  void (*to_c)(const void* app, void* c_sample, CycloneArena& arena);
  /// Copies a C sample into the application sample.
  void (*from_c)(const void* c_sample, void* app);
  /// Fills the zeroed C sample from a default-constructed application sample.
  void (*to_c_default)(void* c_sample, CycloneArena& arena);
};

}  // namespace bus::detail
