// libFuzzer target of the patient-landmark reader read_slicer_markups: any input either parses (every
// position finite) or throws io::ParseError naming the scratch file.
#include <io/error.hpp>
#include <scaling/patient_landmarks.hpp>

#include "patient_file.hpp"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz_scratch_file(data, size, ".mrk.json");
  try {
    for (const auto& l : msk::scaling::read_slicer_markups(path).landmarks)
      if (!l.position.allFinite() || l.name.empty()) std::abort();
  } catch (const msk::io::ParseError& e) {
    if (e.file() != path.string()) std::abort();
  }
  return 0;
}
