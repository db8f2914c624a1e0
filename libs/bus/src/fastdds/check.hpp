#pragma once
// The one place Fast DDS return codes become exceptions.
#include <fastrtps/types/TypesBase.h>

#include <string>

namespace bus::fastdds {

using eprosima::fastrtps::types::ReturnCode_t;

/// Throws VendorError "<what>: <code name>" unless rc is RETCODE_OK.
void check(const ReturnCode_t& rc, const std::string& what);

/// Throws VendorError "<what>: entity not created" when `entity` is null; returns it.
template <class T>
T* check_created(T* entity, const std::string& what);

}  // namespace bus::fastdds

#include <bus/errors.hpp>

namespace bus::fastdds {
template <class T>
T* check_created(T* entity, const std::string& what) {
  if (entity == nullptr) throw VendorError("Fast DDS: " + what + ": entity not created", -1);
  return entity;
}
}  // namespace bus::fastdds
