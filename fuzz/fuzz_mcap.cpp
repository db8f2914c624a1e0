// libFuzzer target of the MCAP reader: any input goes through scan (which never throws for
// content) and Reader with for_each_message (which throws only FormatError); neither may
// crash, hang or allocate beyond its caps. The input is a scratch file (in /dev/shm when
// there is one) because both read files with pread, a chunk at a time.
#include <mcap/reader.hpp>

#include "patient_file.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fuzz_scratch_file(data, size, ".mcap");
  uint64_t delivered = 0;
  const mcap::ScanReport report = mcap::scan(path, [&](const mcap::Channel& c, const mcap::Message& m) {
    if (c.id != m.channel_id) throw std::logic_error("message delivered with another channel");
    ++delivered;
  });
  if (delivered != report.messages || report.valid_end > size) throw std::logic_error("inconsistent scan report");
  try {
    const mcap::Reader reader(path);
    reader.for_each_message([&](const mcap::Channel& c, const mcap::Message& m) {
      if (c.id != m.channel_id) throw std::logic_error("message delivered with another channel");
    });
  } catch (const mcap::FormatError&) {
  }
  return 0;
}
