// libFuzzer target of the TRC reader: any input either parses or throws ParseError; a parsed
// trial satisfies its invariants and survives a write → read round trip unchanged.
#include <io/trc.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  msk::io::TrcReadResult r;
  try {
    r = msk::io::parse_trc(text, "fuzz.trc");
  } catch (const msk::io::ParseError&) {
    return 0;
  }
  r.trial.check();  // throws (and so reports) if the reader broke an invariant
  const auto back = msk::io::parse_trc(msk::io::format_trc(r.trial, {.units = "m"}), "fuzz-roundtrip.trc");
  if (back.trial.marker_names != r.trial.marker_names || back.trial.times_s != r.trial.times_s ||
      back.trial.valid != r.trial.valid)
    std::abort();
  for (Eigen::Index i = 0; i < r.trial.positions_m.size(); ++i) {
    const double a = r.trial.positions_m.data()[i];
    const double b = back.trial.positions_m.data()[i];
    if (!(a == b || (std::isnan(a) && std::isnan(b)))) std::abort();
  }
  return 0;
}
