#pragma once
/// \file What the bus tells about a received sample besides its data.
#include <array>
#include <cstdint>
#include <string>

namespace bus {

/// The RTPS GUID of a data writer (12-byte participant prefix + 4-byte entity id).
struct WriterGuid {
  std::array<uint8_t, 16> bytes{};
  /// Hex text "xxxxxxxx.xxxxxxxx.xxxxxxxx.xxxxxxxx".
  std::string to_string() const;
  bool operator==(const WriterGuid&) const = default;
};

/// Metadata of one received sample.
struct SampleInfo {
  int64_t source_stamp_ns = 0;   ///< writer's source timestamp, ns since the Unix epoch
  int64_t receive_stamp_ns = 0;  ///< when the bus handed the sample out, ns since the Unix epoch
  WriterGuid writer;             ///< zero when the vendor could not tell
  uint64_t sequence_number = 0;  ///< writer's sequence number, 0 when the vendor does not expose it
};

/// Nanoseconds since the Unix epoch on the system clock (the clock source stamps use).
int64_t now_ns() noexcept;

/// The host name services report on their status: $MSK_HOST_NAME when set (a supervisor
/// names each host of a deployment so), else this machine's ("unknown" if it cannot be read).
std::string host_name();

}  // namespace bus
