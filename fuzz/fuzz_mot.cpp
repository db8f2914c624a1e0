// libFuzzer target of the MOT/STO reader: any input either parses or throws ParseError.
#include <io/mot.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto t = msk::io::parse_mot(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.mot");
    if (t.values.rows() != static_cast<Eigen::Index>(t.times_s.size()) ||
        t.values.cols() != static_cast<Eigen::Index>(t.names.size()) || t.translational.size() != t.names.size())
      std::abort();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
