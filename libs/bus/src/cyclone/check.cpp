#include "check.hpp"

#include <bus/errors.hpp>

namespace bus::cyclone {

dds_return_t check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw VendorError("Cyclone DDS: " + what + ": " + dds_strretcode(rc), rc);
  return rc;
}

void Entity::reset() noexcept {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

}  // namespace bus::cyclone
