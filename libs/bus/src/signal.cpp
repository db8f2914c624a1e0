#include <bus/detail/dispatcher.hpp>
#include <bus/detail/signal.hpp>
#include <bus/sample_info.hpp>
#include <bus/waitset.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace bus {
namespace detail {

void Signal::notify() {
  {
    std::lock_guard hook_lock(hook_mutex_);
    if (hook_) hook_();
  }
  std::vector<std::shared_ptr<Signal>> observers;
  {
    std::lock_guard lock(mutex_);
    ++generation_;
    for (auto& w : observers_)
      if (auto s = w.lock()) observers.push_back(std::move(s));
  }
  changed_.notify_all();
  for (auto& s : observers) s->notify();
}

void Signal::set_inline_hook(std::function<void()> hook) {
  std::lock_guard hook_lock(hook_mutex_);
  hook_ = std::move(hook);
}

uint64_t Signal::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

bool Signal::wait_past(uint64_t seen, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return generation_ != seen; });
}

void Signal::add_observer(const std::shared_ptr<Signal>& observer) {
  std::lock_guard lock(mutex_);
  observers_.push_back(observer);
}

void Signal::remove_observer(const Signal* observer) {
  std::lock_guard lock(mutex_);
  std::erase_if(observers_, [&](const std::weak_ptr<Signal>& w) {
    auto s = w.lock();
    return !s || s.get() == observer;
  });
}

Dispatcher::Dispatcher(std::shared_ptr<Signal> signal, std::function<void()> drain)
    : signal_(std::move(signal)), drain_(std::move(drain)) {
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      const uint64_t seen = signal_->generation();
      drain_();
      signal_->wait_past(seen, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    }
  });
}

Dispatcher::~Dispatcher() {
  stop_.store(true);
  signal_->notify();
  thread_.join();
}

}  // namespace detail

WaitSet::~WaitSet() {
  for (auto& w : attached_)
    if (auto s = w.lock()) s->remove_observer(own_.get());
}

void WaitSet::attach_signal(const std::shared_ptr<detail::Signal>& signal) {
  signal->add_observer(own_);
  attached_.push_back(signal);
  seen_ = ~uint64_t{0};  // data may already be waiting: the first wait returns at once
}

bool WaitSet::wait(std::chrono::milliseconds timeout) {
  const bool moved = own_->wait_past(seen_, std::chrono::steady_clock::now() + timeout);
  seen_ = own_->generation();
  return moved;
}

std::string WriterGuid::to_string() const {
  std::string out;
  char buf[3];
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i > 0 && i % 4 == 0) out += '.';
    std::snprintf(buf, sizeof buf, "%02x", bytes[i]);
    out += buf;
  }
  return out;
}

std::string host_name() {
  // A supervisor names the host of each instance so (network namespaces share one host name).
  if (const char* named = std::getenv("MSK_HOST_NAME"); named && *named) return named;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "unknown";
  return host;
}

int64_t now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace bus
