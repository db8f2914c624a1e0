// libFuzzer target of the DDS Security documents a participant is given: the S/MIME envelope
// (verify_smime, against a CA made once) and the permissions' grants (read_grants, tinyxml2).
// Any input either passes or throws SecurityError; nothing else may escape.
#include <security/files.hpp>
#include <security/pki.hpp>
#include <security/smime.hpp>

#include "grants.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

const msk::security::Certificate& fuzz_ca() {
  static const auto key = msk::security::PrivateKey::generate();
  static const auto ca = msk::security::make_ca(key, "CN=fuzz CA,O=MSK,C=DE", msk::security::valid_for(std::chrono::hours(24)));
  return ca;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1)
      (void)msk::security::verify_smime(text, fuzz_ca(), "fuzz.p7s");
    else
      (void)msk::security::detail::read_grants(text, "fuzz.xml");
  } catch (const msk::security::SecurityError&) {
  }
  return 0;
}
