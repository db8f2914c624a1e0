#include "backend.hpp"
#include "fd_sample.hpp"
#include "raw_type.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <cstring>
#include <deque>
#include <mutex>
#include <variant>
#include <vector>

namespace bus::fastdds {
namespace {

/// Untaken samples above which a keep-all reader's listener moves them out of the DDS history.
/// Fast DDS 2.9 searches that history linearly on every heartbeat and acknack it handles
/// (ReaderHistory::remove_fragmented_changes_until, History::get_change_nts from
/// StatefulReader::send_acknack), so a backlog of n untaken samples costs O(n) per control
/// message: a fast keep-all source into a busy reader spent more than half its CPU there.
/// Below the threshold the application's thread takes (and deserializes) as before.
constexpr uint64_t kSpillAbove = 32;

/// The reader whose listener this thread is running (Fast DDS calls it holding that reader's
/// own lock): a take from there must not wait for the spill lock (see FastddsReader::take_one).
thread_local const void* t_listening = nullptr;

void fill_info(const dds::SampleInfo& si, SampleInfo& info) {
  info.source_stamp_ns =
      static_cast<int64_t>(si.source_timestamp.seconds()) * 1000000000 + si.source_timestamp.nanosec();
  info.receive_stamp_ns = now_ns();
  info.writer = to_writer_guid(si.sample_identity.writer_guid());
  info.sequence_number = static_cast<uint64_t>(si.sample_identity.sequence_number().to64long());
}

class FastddsReader final : public detail::ReaderBackend, private dds::DataReaderListener {
 public:
  FastddsReader(dds::Subscriber* subscriber, dds::Topic* topic, const TypeSupport& type, const dds::DataReaderQos& qos,
                bool keep_all, detail::EndpointMode mode)
      : type_(type), topic_name_(topic->get_name()), spills_(keep_all), mode_(mode) {
    reader_ = own(subscriber,
                  subscriber->create_datareader(
                      topic, qos, this, dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()),
                  "create reader on", topic_name_);
    check(reader_->enable(), "enable reader on", topic_name_);
  }

  bool take(void* sample, SampleInfo& info) override {
    Taken t;
    if (!take_one(t, info)) return false;
    type_.fastdds->from_fd(std::get<std::unique_ptr<FdSample>>(t)->get(), sample);
    return true;
  }

  bool take_serialized(std::vector<std::byte>& cdr, SampleInfo& info) override {
    std::unique_lock lock(spill_mutex_, std::defer_lock);
    if (!lock_for_take(lock)) return false;
    if (!spilled_.empty()) {
      cdr = std::move(std::get<RawSample>(spilled_.front().sample).cdr);
      info = spilled_.front().info;
      spilled_.pop_front();
      return true;
    }
    // Deserialized into the caller's buffer (RawPubSubType assigns into it), so a recorder's
    // buffers are reused instead of one allocated, faulted in and freed per sample.
    RawSample raw{std::move(cdr)};
    const bool taken = take_into(&raw, info);
    cdr = std::move(raw.cdr);
    return taken;
  }

  size_t matched_count() const override {
    dds::SubscriptionMatchedStatus st;
    check(reader_->get_subscription_matched_status(st), "subscription matched status");
    return static_cast<size_t>(st.current_count);
  }

  std::vector<WriterGuid> matched_writers() const override {
    std::lock_guard lock(writers_mutex_);
    return writers_;
  }

 private:
  /// A sample as the reader's mode takes it: a generated sample, or CDR bytes.
  using Taken = std::variant<std::unique_ptr<FdSample>, RawSample>;
  struct Spilled {
    Taken sample;
    SampleInfo info;
  };

  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    {
      // Fast DDS 2.9 does not implement get_matched_publications, so the reader keeps the set
      // itself: each callback names the one writer matched or lost (its handle is its GUID).
      eprosima::fastrtps::rtps::GUID_t guid;
      eprosima::fastrtps::rtps::iHandle2GUID(guid, status.last_publication_handle);
      const WriterGuid writer = to_writer_guid(guid);
      std::lock_guard lock(writers_mutex_);
      std::erase(writers_, writer);
      if (status.current_count_change > 0) writers_.push_back(writer);
    }
    matched_->notify();
  }

  void on_data_available(dds::DataReader*) override {
    t_listening = this;
    if (spills_) spill();
    signal_->notify();  // may run an inline callback that takes on this thread
    t_listening = nullptr;
  }

  /// Moves every untaken sample into spilled_ once more than kSpillAbove wait. Never waits for
  /// spill_mutex_: a consumer holding it may be waiting for the reader lock this thread holds.
  void spill() {
    std::unique_lock lock(spill_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || reader_->get_unread_count() <= kSpillAbove) return;
    for (;;) {
      Spilled s;
      if (!take_from_history(s.sample, s.info)) break;
      spilled_.push_back(std::move(s));
    }
  }

  /// Locks `lock` (on spill_mutex_) for a take; false when that would risk a deadlock.
  bool lock_for_take(std::unique_lock<std::mutex>& lock) {
    if (t_listening == this) {
      // An inline callback holds the reader lock: waiting here could deadlock with a
      // consumer on another thread that holds spill_mutex_ and waits for that lock.
      return lock.try_lock();
    }
    lock.lock();
    return true;
  }

  /// The oldest sample: spilled ones were taken from the history before anything still in it.
  bool take_one(Taken& out, SampleInfo& info) {
    std::unique_lock lock(spill_mutex_, std::defer_lock);
    if (!lock_for_take(lock)) return false;
    if (!spilled_.empty()) {
      out = std::move(spilled_.front().sample);
      info = spilled_.front().info;
      spilled_.pop_front();
      return true;
    }
    return take_from_history(out, info);
  }

  /// Takes the next valid sample out of the DDS history; false when none is there.
  bool take_from_history(Taken& out, SampleInfo& info) {
    if (mode_ == detail::EndpointMode::typed) {
      auto fd = std::make_unique<FdSample>(*type_.fastdds);
      if (!take_into(fd->get(), info)) return false;
      out = std::move(fd);
    } else {
      RawSample raw;
      if (!take_into(&raw, info)) return false;
      out = std::move(raw);
    }
    return true;
  }

  bool take_into(void* data, SampleInfo& info) {
    for (;;) {
      dds::SampleInfo si;
      const ReturnCode_t rc = reader_->take_next_sample(data, &si);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) return false;
      check(rc, "take on", topic_name_);
      if (!si.valid_data) continue;
      fill_info(si, info);
      return true;
    }
  }

  const TypeSupport& type_;
  std::string topic_name_;
  const bool spills_;  // keep-all only: a keep-last history must keep dropping its oldest
  const detail::EndpointMode mode_;
  mutable std::mutex writers_mutex_;
  std::vector<WriterGuid> writers_;  // matched, in the order they matched
  std::mutex spill_mutex_;  // orders takes from spilled_ and from the history
  std::deque<Spilled> spilled_;
  Child<dds::Subscriber, dds::DataReader> reader_;  // last: deleted first, so no listener call outlives the rest
};

}  // namespace

std::unique_ptr<detail::ReaderBackend> make_reader(dds::Subscriber* subscriber, dds::Topic* topic,
                                                   const TypeSupport& type, const QosSettings& qos,
                                                   detail::EndpointMode mode) {
  return std::make_unique<FastddsReader>(subscriber, topic, type, reader_qos(subscriber, qos), qos.history_depth == 0,
                                         mode);
}

}  // namespace bus::fastdds
