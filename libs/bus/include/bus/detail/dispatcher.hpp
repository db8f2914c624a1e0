#pragma once
/// \file A thread that runs a drain function whenever a Signal is raised.
#include <bus/detail/signal.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

namespace bus::detail {

/// Runs `drain` on its own thread after every notification of `signal` (and once at
/// start). Stops and joins on destruction.
class Dispatcher {
 public:
  Dispatcher(std::shared_ptr<Signal> signal, std::function<void()> drain);
  ~Dispatcher();
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

 private:
  std::shared_ptr<Signal> signal_;
  std::function<void()> drain_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace bus::detail
