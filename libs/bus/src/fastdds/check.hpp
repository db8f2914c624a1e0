#pragma once
// The one place Fast DDS return codes become exceptions.
#include <fastrtps/types/TypesBase.h>

#include <string>
#include <string_view>

namespace bus::fastdds {

using eprosima::fastrtps::types::ReturnCode_t;

/// Throws VendorError "<action> '<subject>': <code name>" unless rc is RETCODE_OK; the
/// message is only built on failure.
void check(const ReturnCode_t& rc, std::string_view action, std::string_view subject = {});

/// Throws VendorError "<what>: entity not created" when `entity` is null; returns it.
template <class T>
T* check_created(T* entity, std::string_view action, std::string_view subject = {});

}  // namespace bus::fastdds

#include <bus/errors.hpp>

namespace bus::fastdds {
template <class T>
T* check_created(T* entity, std::string_view action, std::string_view subject) {
  if (entity == nullptr) {
    std::string what = "Fast DDS: " + std::string(action);
    if (!subject.empty()) what += " '" + std::string(subject) + "'";
    throw VendorError(what + ": entity not created", -1);
  }
  return entity;
}
}  // namespace bus::fastdds
