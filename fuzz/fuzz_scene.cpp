// libFuzzer target of the recorder's Foxglove scene (recorder/scene.hpp): the first byte picks
// one of the wire types SceneBuilder draws, the rest is that type's sample, fed to one builder
// that lives across inputs (so model samples shape the frames after them, as in a recording).
// Bytes that are not the type may only throw cdr::CdrError; every message made is on one of
// the scene channels and decodes as that channel's type.
#include <recorder/scene.hpp>

#include <cdr/stream.hpp>
#include <scene/cdr.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

namespace {

// The first byte of an input, modulo 11, indexes this list (the seeds in seeds/fuzz_scene too).
constexpr std::array<const char*, 11> kTypes = {"msk::ModelInfo",    "msk::MuscleDefinition", "msk::JointDefinition",
                                                "msk::MarkerSet",    "msk::MeshPart",         "msk::RegionPoses",
                                                "msk::MarkerFrame",  "msk::JointCentres",     "msk::LineOfActionPaths",
                                                "msk::DeformedMesh", "msk::FibreSet"};

constexpr int64_t kReceiveNs = 1'700'000'000'000'000'000;

/// Aborts unless `m` is a message of its channel's type.
void check(const msk::recorder::SceneMessage& m) {
  namespace fx = msk::scene;
  try {
    switch (m.channel) {
      case 0:
        (void)msk::cdr::decode<fx::SceneUpdate>(m.cdr);
        break;
      case 1:
        (void)msk::cdr::decode<fx::FrameTransforms>(m.cdr);
        break;
      case 2:
        (void)msk::cdr::decode<fx::FrameSeries>(m.cdr);
        break;
      default:
        std::abort();  // not a scene channel
    }
  } catch (const msk::cdr::CdrError&) {
    std::abort();  // the builder wrote bytes its own types do not read
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static msk::recorder::SceneBuilder scene;
  const char* type = kTypes[data[0] % kTypes.size()];
  const std::span<const std::byte> sample(reinterpret_cast<const std::byte*>(data + 1), size - 1);
  try {
    for (const auto& m : scene.add(type, sample, kReceiveNs)) check(m);
  } catch (const msk::cdr::CdrError&) {
  }
  return 0;
}
