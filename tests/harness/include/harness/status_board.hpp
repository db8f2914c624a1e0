#pragma once
/// \file The newest status/services sample of every service instance, as a test sees it.
#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <wire/types.hpp>

#include <map>
#include <string>

namespace msk::testing {

class StatusBoard {
 public:
  explicit StatusBoard(bus::Participant& participant)
      : reader_(participant, bus::topics::status, bus::QosProfile::status) {}

  /// The newest status of instance `service` (after taking what arrived), or null.
  const wire::ServiceStatus* get(const std::string& service) {
    while (auto s = reader_.try_take()) latest_[s->data.service] = s->data;
    const auto it = latest_.find(service);
    return it == latest_.end() ? nullptr : &it->second;
  }
  /// Whether instance `service` says its failover role is `role`.
  bool role_is(const std::string& service, const std::string& role) {
    const auto* s = get(service);
    return s && s->role == role;
  }

 private:
  bus::Reader<wire::ServiceStatus> reader_;
  std::map<std::string, wire::ServiceStatus> latest_;
};

}  // namespace msk::testing
