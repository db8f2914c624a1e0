#include <bus/errors.hpp>
#include <bus/vendor.hpp>

#include <cstdlib>
#include <string>

namespace bus {

Vendor parse_vendor(std::string_view name) {
  if (name == "cyclone" || name == "cyclonedds") return Vendor::cyclone;
  if (name == "fastdds" || name == "fastrtps") return Vendor::fastdds;
  throw ConfigError("unknown DDS vendor '" + std::string(name) + "' (expected 'cyclone' or 'fastdds')");
}

std::string_view to_string(Vendor vendor) noexcept { return vendor == Vendor::cyclone ? "cyclone" : "fastdds"; }

Vendor vendor_from_environment(Vendor fallback) {
  const char* value = std::getenv("MSK_DDS_VENDOR");
  if (value == nullptr || *value == '\0') return fallback;
  try {
    return parse_vendor(value);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("MSK_DDS_VENDOR: ") + e.what());
  }
}

bool vendor_available(Vendor vendor) noexcept {
#ifdef MSK_BUS_WITH_CYCLONE
  if (vendor == Vendor::cyclone) return true;
#endif
#ifdef MSK_BUS_WITH_FASTDDS
  if (vendor == Vendor::fastdds) return true;
#endif
  (void)vendor;
  return false;
}

std::string_view cyclone_interop_tuning_xml() noexcept {
  return "<CycloneDDS><Domain id=\"any\"><Internal>"
         "<SocketReceiveBufferSize min=\"default\" max=\"4MB\"/>"
         "<Watermarks><WhcHigh>8MB</WhcHigh></Watermarks>"
         "</Internal></Domain></CycloneDDS>";
}

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> out;
  for (Vendor v : {Vendor::cyclone, Vendor::fastdds})
    if (vendor_available(v)) out.push_back(v);
  return out;
}

}  // namespace bus
