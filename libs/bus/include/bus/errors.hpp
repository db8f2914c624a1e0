#pragma once
/// \file Exceptions thrown by the bus. Vendor return codes are converted to these in
/// exactly one place per backend (src/cyclone/check.cpp, src/fastdds/check.cpp).
#include <stdexcept>
#include <string>

namespace bus {

/// Base of every error the bus throws; what() names the entity, topic or file concerned.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration problem: unknown vendor name, unreadable or invalid config file,
/// a vendor that was not built in.
class ConfigError : public BusError {
 public:
  using BusError::BusError;
};

/// A DDS call failed; carries the vendor's return code.
class VendorError : public BusError {
 public:
  VendorError(const std::string& what, int code) : BusError(what), code_(code) {}
  /// The vendor's return code (Cyclone dds_return_t or Fast DDS ReturnCode_t value).
  int code() const noexcept { return code_; }

 private:
  int code_;
};

/// A reliable write found no room in the writer's history before its blocking time ran out
/// (a keep-all writer with a reader that does not acknowledge). The sample is not sent.
class WriteTimeout : public VendorError {
 public:
  using VendorError::VendorError;
};

/// A topic exists on the domain with a different type than the one asked for.
class TypeMismatchError : public BusError {
 public:
  using BusError::BusError;
};

/// A sample could not be converted or is malformed (e.g. a key longer than the wire
/// contract allows); the sample is not sent.
class SampleError : public BusError {
 public:
  using BusError::BusError;
};

}  // namespace bus
