#pragma once
// A generated (fastddsgen) sample owned through the type's ops.
#include "type_ops.hpp"

namespace bus::fastdds {

class FdSample {
 public:
  explicit FdSample(const detail::FastddsTypeOps& ops) : ops_(ops), sample_(ops.create_sample()) {}
  ~FdSample() { ops_.destroy_sample(sample_); }
  FdSample(const FdSample&) = delete;
  FdSample& operator=(const FdSample&) = delete;
  void* get() const noexcept { return sample_; }

 private:
  const detail::FastddsTypeOps& ops_;
  void* sample_;
};

}  // namespace bus::fastdds
