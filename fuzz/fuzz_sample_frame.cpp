// libFuzzer target of the recorder's frame header reader: any bytes, as any frame stream type,
// give a frame or none, never a read past the input (ASan) and never an instance longer
// than the input.
#include <recorder/frames.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  for (const char* type : {"msk::RegionPoses", "msk::DeformedMesh"}) {
    const auto f = msk::recorder::sample_frame(type, bytes);
    if (f && f->instance.size() > size) std::abort();
  }
  return 0;
}
