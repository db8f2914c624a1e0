#include "backend.hpp"
#include "fd_sample.hpp"
#include "raw_type.hpp"

#include <bus/errors.hpp>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace bus::fastdds {
namespace {

using eprosima::fastrtps::Duration_t;

const Duration_t kHeartbeatPeriod(0, 100000000);  // Cyclone acks only on heartbeats
// A paced writer (see Pacer) waits for acknowledgements, which readers send on a heartbeat: a
// piggybacked one comes only every send-buffer's worth of data, so the periodic one must be
// prompt. Fast DDS sends it only while something is unacknowledged.
const Duration_t kPacedHeartbeatPeriod(0, 1000000);

/// Keeps a keep-all writer's large samples from overrunning its readers' socket buffers: Fast
/// DDS sends each sample's fragments at once and never waits for readers, so a fast writer of
/// 540 KB samples filled a 4 MB receive buffer within eight samples, and the NACK repairs of
/// the fragments dropped held it to ~700 samples/s (Cyclone's writer holds back at its WhcHigh
/// instead). Once kWindow bytes of large samples went out, the next waits until every reader
/// has acknowledged them, for at most kPatience (a reader that does not answer delays the
/// writer, never fails it). Small samples never wait.
class Pacer {
 public:
  explicit Pacer(bool enabled) : enabled_(enabled) {}
  /// Before writing a sample of size_of() serialized bytes; size_of is asked only by a paced writer
  /// (sizing a generated sample walks it).
  template <class Size>
  void before_write(dds::DataWriter& writer, const Size& size_of) {
    if (!enabled_) return;
    const size_t size = size_of();
    if (size < kLarge) return;
    if (in_flight_ > 0 && in_flight_ + size > kWindow) {
      (void)writer.wait_for_acknowledgments(kPatience);  // timed out: go on regardless
      in_flight_ = 0;
    }
    in_flight_ += size;
  }

 private:
  static constexpr size_t kLarge = 64 << 10;  // fragmented: more than one datagram
  static constexpr size_t kWindow = 2 << 20;  // half the 4 MB receive buffers of both vendors
  static inline const Duration_t kPatience{0, 100000000};
  const bool enabled_;
  size_t in_flight_ = 0;  // large-sample bytes written since every reader last acknowledged
};

bool paced(const QosSettings& s) { return s.reliability == Reliability::reliable && s.history_depth == 0; }

template <class Q>
void apply_common(Q& q, const QosSettings& s) {
  q.reliability().kind =
      s.reliability == Reliability::reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      s.durability == Durability::transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (s.history_depth == 0) {
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  } else {
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = s.history_depth;
  }
  if (s.liveliness_lease.count() > 0) {
    q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = Duration_t(static_cast<double>(s.liveliness_lease.count()) / 1000.0);
    q.liveliness().announcement_period = Duration_t(static_cast<double>(s.liveliness_lease.count()) / 3000.0);
  }
  // Fast DDS limits a keyed topic to 10 instances by default; a model has a part per muscle
  // and bone, and a recorder replays every instance it saw. Fast DDS 2.9 takes no "unlimited"
  // here and wants max_samples >= max_instances * max_samples_per_instance.
  // Keep-all must hold what a busy reader has not taken yet (the default 400 per instance
  // is 2 s of a 200 Hz stream), and keep-last N needs N per instance. Limits, not allocations.
  auto& limits = q.resource_limits();
  limits.max_instances = 4096;
  limits.max_samples_per_instance =
      s.history_depth == 0 ? 65536 : std::max(limits.max_samples_per_instance, s.history_depth);
  limits.max_samples = limits.max_instances * limits.max_samples_per_instance;
  q.ownership().kind = s.ownership == Ownership::exclusive ? dds::EXCLUSIVE_OWNERSHIP_QOS : dds::SHARED_OWNERSHIP_QOS;
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

dds::DataWriterQos writer_qos(dds::Publisher* publisher, const QosSettings& s) {
  dds::DataWriterQos q = publisher->get_default_datawriter_qos();
  apply_common(q, s);
  q.reliability().max_blocking_time = Duration_t(1, 0);
  q.reliable_writer_qos().times.heartbeatPeriod = paced(s) ? kPacedHeartbeatPeriod : kHeartbeatPeriod;
  q.ownership_strength().value = static_cast<uint32_t>(std::max(0, s.ownership_strength));
  // As for Cyclone (apply_endpoint_qos): going away unregisters, never disposes.
  if (s.ownership == Ownership::exclusive) q.writer_data_lifecycle().autodispose_unregistered_instances = false;
  q.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};
  return q;
}

dds::DataReaderQos reader_qos(dds::Subscriber* subscriber, const QosSettings& s) {
  dds::DataReaderQos q = subscriber->get_default_datareader_qos();
  apply_common(q, s);
  q.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0, 0);
  q.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
  return q;
}

namespace {

eprosima::fastrtps::Time_t to_time(int64_t ns) {
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

class FastddsWriter final : public detail::WriterBackend, private dds::DataWriterListener {
 public:
  FastddsWriter(dds::Publisher* publisher, dds::Topic* topic, const TypeSupport& type, const QosSettings& qos,
                detail::EndpointMode mode)
      : type_(type),
        topic_name_(topic->get_name()),
        scratch_(*type.fastdds),
        pacer_(paced(qos)) {
    writer_ = own(publisher,
                  publisher->create_datawriter(topic, writer_qos(publisher, qos), this,
                                               dds::StatusMask::publication_matched()),
                  "create writer on", topic_name_);
    type_support_ = writer_->get_type();
    if (mode == detail::EndpointMode::serialized) validator_ = std::make_unique<RawPubSubType>(*type.fastdds);
  }

  void write(const void* sample, int64_t stamp) override {
    std::lock_guard lock(mutex_);
    type_.fastdds->to_fd(sample, scratch_.get());
    pacer_.before_write(*writer_, [&] { return type_support_.get_serialized_size_provider(scratch_.get())(); });
    check(
        writer_->write_w_timestamp(scratch_.get(), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown, to_time(stamp)),
        "write on", topic_name_);
  }

  void write_serialized(std::span<const std::byte> cdr, int64_t stamp) override {
    RawSample raw{std::vector<std::byte>(cdr.begin(), cdr.end())};
    if (!validator_ || !validator_->valid(raw))
      throw SampleError("serialized sample for '" + topic_name_ + "' is not valid CDR for " + type_.type_name);
    std::lock_guard lock(mutex_);
    pacer_.before_write(*writer_, [&] { return cdr.size(); });
    check(writer_->write_w_timestamp(&raw, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown, to_time(stamp)),
          "write serialized on", topic_name_);
  }

  size_t matched_count() const override {
    dds::PublicationMatchedStatus st;
    check(writer_->get_publication_matched_status(st), "publication matched status");
    return static_cast<size_t>(st.current_count);
  }

  WriterGuid guid() const override { return to_writer_guid(writer_->guid()); }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    const ReturnCode_t rc = writer_->wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>(ms % 1000) * 1'000'000u));
    // Fast DDS 2.9 answers a wait that ran out with RETCODE_ERROR, not RETCODE_TIMEOUT (its
    // DataWriterImpl returns ERROR whenever the RTPS writer's wait for all acknowledgements
    // fails); the writer itself is unharmed, so both mean "not all acknowledged in time".
    if (rc == ReturnCode_t::RETCODE_TIMEOUT || rc == ReturnCode_t::RETCODE_ERROR) return false;
    check(rc, "wait for acknowledgments");
    return true;
  }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus&) override { matched_->notify(); }

  const TypeSupport& type_;
  std::string topic_name_;
  std::mutex mutex_;
  FdSample scratch_;  // reused per write so vectors keep their capacity
  Pacer pacer_;       // under mutex_
  std::unique_ptr<RawPubSubType> validator_;
  Child<dds::Publisher, dds::DataWriter> writer_;
  dds::TypeSupport type_support_;  // the registered type: sizes samples for the pacer
};

}  // namespace

std::unique_ptr<detail::WriterBackend> make_writer(dds::Publisher* publisher, dds::Topic* topic,
                                                   const TypeSupport& type, const QosSettings& qos,
                                                   detail::EndpointMode mode) {
  return std::make_unique<FastddsWriter>(publisher, topic, type, qos, mode);
}

}  // namespace bus::fastdds
