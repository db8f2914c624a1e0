#include "check.hpp"

#include <bus/errors.hpp>

namespace bus::fastdds {
namespace {

const char* code_name(uint32_t code) {
  switch (code) {
    case ReturnCode_t::RETCODE_OK:
      return "ok";
    case ReturnCode_t::RETCODE_ERROR:
      return "error";
    case ReturnCode_t::RETCODE_UNSUPPORTED:
      return "unsupported";
    case ReturnCode_t::RETCODE_BAD_PARAMETER:
      return "bad parameter";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET:
      return "precondition not met";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES:
      return "out of resources";
    case ReturnCode_t::RETCODE_NOT_ENABLED:
      return "not enabled";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY:
      return "immutable policy";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY:
      return "inconsistent policy";
    case ReturnCode_t::RETCODE_ALREADY_DELETED:
      return "already deleted";
    case ReturnCode_t::RETCODE_TIMEOUT:
      return "timeout";
    case ReturnCode_t::RETCODE_NO_DATA:
      return "no data";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION:
      return "illegal operation";
    default:
      return "unknown return code";
  }
}

}  // namespace

void check(const ReturnCode_t& rc, std::string_view action, std::string_view subject) {
  if (rc == ReturnCode_t::RETCODE_OK) return;
  std::string what = "Fast DDS: " + std::string(action);
  if (!subject.empty()) what += " '" + std::string(subject) + "'";
  if (rc == ReturnCode_t::RETCODE_TIMEOUT) throw WriteTimeout(what + ": " + code_name(rc()), static_cast<int>(rc()));
  throw VendorError(what + ": " + code_name(rc()), static_cast<int>(rc()));
}

}  // namespace bus::fastdds
