#pragma once
/// \file Which DDS implementation backs a participant.
#include <string_view>
#include <vector>

namespace bus {

/// The DDS implementations the bus can run on.
enum class Vendor { cyclone, fastdds };

/// Parses "cyclone" / "cyclonedds" or "fastdds" / "fastrtps" (case-sensitive).
/// \throws ConfigError naming the value and the accepted names.
Vendor parse_vendor(std::string_view name);

/// The canonical name of a vendor ("cyclone" or "fastdds").
std::string_view to_string(Vendor vendor) noexcept;

/// The vendor named by the environment variable MSK_DDS_VENDOR, or `fallback` when unset.
/// \throws ConfigError when the variable holds an unknown name.
Vendor vendor_from_environment(Vendor fallback = Vendor::cyclone);

/// True when this build contains the backend for `vendor`.
bool vendor_available(Vendor vendor) noexcept;

/// The vendors built into this binary, in a stable order.
std::vector<Vendor> available_vendors();

/// The Cyclone DDS XML fragment every Cyclone participant of the bus runs with (large
/// socket receive buffers, a deep writer history cache: what 540 KB - 4 MB samples to and
/// from Fast DDS need, see docs/interop.md). Tools that run Cyclone outside
/// the bus (the ddsperf reference in bench/) use it to measure under the same settings.
std::string_view cyclone_interop_tuning_xml() noexcept;

}  // namespace bus
