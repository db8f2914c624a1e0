// Deployment files (msk-launch check): any text either parses into a valid deployment or
// throws DeploymentError; nothing else escapes, nothing crashes. Config files are not looked
// up (the fuzzer's paths are arbitrary).
#include <deploy/deployment.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto d = msk::deploy::parse_deployment(text, "/fuzz/deploy/input.textproto",
                                                 {.data_root = "/fuzz/data", .check_files = false});
    for (const auto& s : d.services)
      if (!d.find_host(s.host)) __builtin_trap();  // every service's host exists once valid
  } catch (const msk::deploy::DeploymentError&) {
  }
  return 0;
}
