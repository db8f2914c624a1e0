#pragma once
/// \file The readers' side of a match, told on the bus (topic status/matches). A volatile reader
/// drops what a writer sends before the reader has matched that writer in turn, and the
/// writer's own matched count says nothing of that side (docs/interop.md, "Start-up loss"). So
/// each service reports which writers its stream readers have matched, and a writer that must
/// not lose its first frames waits until the readers it counts have listed it.
#include <bus/participant.hpp>
#include <bus/sample_info.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace bus::detail {
class Signal;
}

namespace msk::runtime {

/// Publishes, on status/matches, the writers each watched reader has matched: once when it is
/// watched and again whenever that set changes, from a thread of its own. Thread-safe.
class ReaderMatchReporter {
 public:
  /// `service` is the instance name the service reports its status as
  /// (StatusPublisher::service()); the host is bus::host_name().
  /// \throws bus::BusError when the writer cannot be created (e.g. access control refuses it).
  ReaderMatchReporter(const bus::Participant& participant, std::string service);
  /// Stops the thread; the reports stay with the readers of status/matches that have them.
  ~ReaderMatchReporter();
  ReaderMatchReporter(const ReaderMatchReporter&) = delete;
  ReaderMatchReporter& operator=(const ReaderMatchReporter&) = delete;

  /// Reports `reader`'s matched writers (a bus::Reader or bus::UntypedReader) from now on.
  /// The reader must outlive this reporter.
  template <class R>
  void watch(const R& reader) {
    watch(reader.topic(), reader.matched_signal(), [&reader] { return reader.matched_writers(); });
  }
  /// The same for any reader: `changed` is raised when `writers()` may have changed.
  void watch(const std::string& topic, std::shared_ptr<bus::detail::Signal> changed,
             std::function<std::vector<bus::WriterGuid>()> writers);

 private:
  struct Watched {
    std::string topic;
    std::shared_ptr<bus::detail::Signal> changed;
    std::function<std::vector<bus::WriterGuid>()> writers;
    std::vector<std::string> reported;  // sorted GUID texts last published
    bool published = false;
  };
  void run();
  void publish_changes();

  std::string service_, host_;
  bus::Writer<wire::ReaderMatches> writer_;
  std::shared_ptr<bus::detail::Signal> wake_;  // observes every watched reader's signal
  std::mutex mutex_;
  std::vector<Watched> watched_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the rest is whole
};

/// Waits until `n` readers of `topic` (of any services) report on status/matches that they
/// have matched `writer`, or `timeout` passes; returns how many have (at most the count
/// reached when it returned, which is >= n on success). Reports of readers that have since
/// gone keep counting only if they named this writer, whose GUID is new with each process.
/// \throws bus::BusError when the reader of status/matches cannot be created.
size_t wait_for_readers_matched(const bus::Participant& participant, const std::string& topic,
                                const bus::WriterGuid& writer, size_t n, std::chrono::milliseconds timeout);

}  // namespace msk::runtime
