// libFuzzer target of the patient-landmark reader read_marker_mapping: any input either parses (every
// position finite) or throws io::ParseError naming the scratch file.
#include <io/error.hpp>
#include <scaling/patient_landmarks.hpp>

#include "patient_file.hpp"

#include <cstdlib>
#include <type_traits>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz_scratch_file(data, size, ".csv");
  try {
    const auto result = msk::scaling::read_marker_mapping(path);
    if constexpr (std::is_same_v<std::decay_t<decltype(result)>, msk::scaling::PatientLandmarks>) {
      for (const auto& l : result.landmarks)
        if (!l.position.allFinite() || l.name.empty()) std::abort();
    } else {
      for (const auto& m : result)
        if (m.marker.empty() || m.landmark.empty() || !(m.weight > 0)) std::abort();
    }
  } catch (const msk::io::ParseError& e) {
    if (e.file() != path.string()) std::abort();
  }
  return 0;
}
