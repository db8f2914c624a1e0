#pragma once
// The one place Cyclone DDS return codes become exceptions, and the RAII entity handle.
#include <dds/dds.h>

#include <string>
#include <string_view>
#include <utility>

namespace bus::cyclone {

/// Throws VendorError "<action> '<subject>': <dds_strretcode>" when rc < 0; returns rc
/// otherwise. The message is only built on failure (this sits on every write and take).
dds_return_t check(dds_return_t rc, std::string_view action, std::string_view subject = {});

/// An owned Cyclone entity, deleted (with its children) on destruction.
class Entity {
 public:
  Entity() = default;
  /// Takes ownership of `handle`. \throws VendorError when handle is an error code.
  Entity(dds_entity_t handle, const std::string& what) : handle_(check(handle, what)) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : handle_(std::exchange(o.handle_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = std::exchange(o.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const noexcept { return handle_; }
  void reset() noexcept;

 private:
  dds_entity_t handle_ = 0;
};

/// An owned listener; Cyclone copies it into each entity it is given to.
class Listener {
 public:
  /// A listener whose callbacks get `arg`.
  explicit Listener(void* arg) : listener_(dds_create_listener(arg)) {}
  ~Listener() { dds_delete_listener(listener_); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  dds_listener_t* get() const noexcept { return listener_; }

 private:
  dds_listener_t* listener_;
};

/// An owned QoS object.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

}  // namespace bus::cyclone
