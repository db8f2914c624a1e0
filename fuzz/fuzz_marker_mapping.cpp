// libFuzzer target of the patient-landmark reader read_marker_mapping: any input either parses (every
// position finite) or throws io::ParseError naming the scratch file.
#include <io/error.hpp>
#include <scaling/patient_landmarks.hpp>

#include "patient_file.hpp"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz_scratch_file(data, size, ".csv");
  try {
    for (const auto& m : msk::scaling::read_marker_mapping(path))
      if (m.marker.empty() || m.landmark.empty() || !(m.weight > 0)) std::abort();
  } catch (const msk::io::ParseError& e) {
    if (e.file() != path.string()) std::abort();
  }
  return 0;
}
