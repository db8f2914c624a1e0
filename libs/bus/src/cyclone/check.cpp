#include "check.hpp"

#include <bus/errors.hpp>

namespace bus::cyclone {

dds_return_t check(dds_return_t rc, std::string_view action, std::string_view subject) {
  if (rc >= 0) return rc;
  std::string what = "Cyclone DDS: " + std::string(action);
  if (!subject.empty()) what += " '" + std::string(subject) + "'";
  if (rc == DDS_RETCODE_TIMEOUT) throw WriteTimeout(what + ": " + dds_strretcode(rc), rc);
  throw VendorError(what + ": " + dds_strretcode(rc), rc);
}

void Entity::reset() noexcept {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

}  // namespace bus::cyclone
