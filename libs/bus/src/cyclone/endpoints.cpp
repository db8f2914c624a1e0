#include "backend.hpp"

#include <bus/errors.hpp>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <array>
#include <cstring>
#include <map>
#include <mutex>
#include <utility>

namespace bus::cyclone {
namespace {

/// Zeroed, maximally aligned storage for one C sample.
class CSample {
 public:
  explicit CSample(size_t size)
      : words_((size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t)),
        storage_(std::make_unique<std::max_align_t[]>(words_)) {}
  void* get() const noexcept { return storage_.get(); }
  /// Zeroes the sample again for reuse.
  void clear() noexcept { std::memset(storage_.get(), 0, words_ * sizeof(std::max_align_t)); }

 private:
  size_t words_;
  std::unique_ptr<std::max_align_t[]> storage_;
};

const detail::CycloneTypeOps& ops_of(const TypeSupport& type) {
  if (type.cyclone == nullptr) throw ConfigError(std::string("type ") + type.type_name + " has no Cyclone support");
  return *type.cyclone;
}

/// The C sample a reader takes into, kept for the reader's life so the buffers Cyclone
/// allocates in it (sequences, strings) are reused by the next take. It comes from dds_alloc:
/// reused storage of our own allocation corrupted the heap.
class TakeBuffer {
 public:
  explicit TakeBuffer(const TypeSupport& type) : type_(type), sample_(dds_alloc(ops_of(type).c_sample_size)) {}
  ~TakeBuffer() { dds_sample_free(sample_, ops_of(type_).descriptor, DDS_FREE_ALL); }
  TakeBuffer(const TakeBuffer&) = delete;
  TakeBuffer& operator=(const TakeBuffer&) = delete;
  void* get() const noexcept { return sample_; }

 private:
  const TypeSupport& type_;
  void* sample_;
};

/// Drops the reference a serdata holds (and with the last one, the sertype it keeps alive).
struct SerdataUnref {
  void operator()(ddsi_serdata* sd) const noexcept { ddsi_serdata_unref(sd); }
};
using SerdataRef = std::unique_ptr<ddsi_serdata, SerdataUnref>;

Entity make_topic(dds_entity_t participant, const TypeSupport& type, const std::string& name) {
  return {dds_create_topic(participant, ops_of(type).descriptor, name.c_str(), nullptr, nullptr),
          "create topic '" + name + "' of type " + type.type_name};
}

class CycloneWriter final : public detail::WriterBackend {
 public:
  CycloneWriter(dds_entity_t participant, dds_entity_t publisher, const TypeSupport& type, const std::string& topic,
                const QosSettings& settings)
      : type_(type),
        topic_name_(topic),
        topic_(make_topic(participant, type, topic)),
        scratch_(ops_of(type).c_sample_size) {
    Qos qos;
    apply_endpoint_qos(qos.get(), settings);
    Listener listener(static_cast<detail::WriterBackend*>(this));
    dds_lset_publication_matched(listener.get(), [](dds_entity_t, const dds_publication_matched_status_t, void* arg) {
      static_cast<detail::WriterBackend*>(arg)->matched_signal()->notify();
    });
    writer_ = Entity(dds_create_writer(publisher, topic_.get(), qos.get(), listener.get()),
                     "create writer on '" + topic + "'");
  }

  void write(const void* sample, int64_t stamp) override {
    std::lock_guard lock(scratch_mutex_);
    scratch_.clear();
    detail::CycloneArena arena;
    ops_of(type_).to_c(sample, scratch_.get(), arena);
    check(dds_write_ts(writer_.get(), scratch_.get(), stamp), "write on", topic_name_);
  }

  void write_serialized(std::span<const std::byte> cdr, int64_t stamp) override {
    const auto* head = reinterpret_cast<const unsigned char*>(cdr.data());
    if (head[0] != 0 || head[1] > 1)
      throw SampleError("serialized sample for '" + topic_name_ + "' has encapsulation " + std::to_string(head[0]) +
                        "," + std::to_string(head[1]) + "; only plain CDR (XCDR1) is accepted");
    validate(cdr);
    prepare_serialized();
    ddsrt_iovec_t iov{const_cast<std::byte*>(cdr.data()), static_cast<ddsrt_iov_len_t>(cdr.size())};
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(sertype_->type, SDK_DATA, 1, &iov, cdr.size());
    if (sd == nullptr) throw SampleError("Cyclone DDS rejected the serialized sample for '" + topic_name_ + "'");
    sd->statusinfo = 0;
    sd->timestamp.v = stamp;
    // dds_forwardcdr keeps the serdata's source timestamp (dds_writecdr stamps it now).
    check(dds_forwardcdr(writer_.get(), sd), "write serialized on", topic_name_);
  }

  size_t matched_count() const override {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(writer_.get(), &st), "publication matched status");
    return st.current_count;
  }

  WriterGuid guid() const override {
    dds_guid_t g{};
    check(dds_get_guid(writer_.get(), &g), "writer GUID");
    WriterGuid out;
    std::memcpy(out.bytes.data(), g.v, 16);
    return out;
  }

  /// Finds the sertype serialized writes wrap their bytes in (once).
  void prepare_serialized() {
    if (!sertype_) sertype_ = probe_sertype();
  }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count()));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, "wait for acknowledgments");
    return true;
  }

 private:
  /// Checks hostile bytes against the type's CDR program before they reach the wire.
  void validate(std::span<const std::byte> cdr) const {
    const auto* head = reinterpret_cast<const unsigned char*>(cdr.data());
    std::vector<char> body(cdr.size() - 4);
    std::memcpy(body.data(), cdr.data() + 4, body.size());
    const bool swap = (head[1] == 1) != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
    uint32_t offset = 0;
    if (dds_stream_normalize_data(body.data(), &offset, static_cast<uint32_t>(body.size()), swap, 1,
                                  ops_of(type_).descriptor->m_ops) == nullptr)
      throw SampleError("serialized sample for '" + topic_name_ + "' is not valid CDR for " + type_.type_name +
                        " (checked up to byte " + std::to_string(offset + 4) + ")");
  }

  /// Cyclone 0.10 has no public call returning a writer's sertype, which wrapping
  /// foreign bytes in a serdata needs. A private probe topic of the same type (same
  /// descriptor, so the domain shares one sertype) yields one serdata whose type is it;
  /// holding that serdata keeps the sertype alive.
  SerdataRef probe_sertype() {
    const std::string name = "msk_sertype_probe_" + std::to_string(reinterpret_cast<uintptr_t>(this));
    dds_entity_t participant = dds_get_participant(writer_.get());
    Entity topic(dds_create_topic(participant, ops_of(type_).descriptor, name.c_str(), nullptr, nullptr),
                 "create sertype probe topic");
    Qos qos;
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    Entity reader(dds_create_reader(participant, topic.get(), qos.get(), nullptr), "create sertype probe reader");
    Entity writer(dds_create_writer(participant, topic.get(), qos.get(), nullptr), "create sertype probe writer");
    CSample empty(ops_of(type_).c_sample_size);
    detail::CycloneArena arena;
    ops_of(type_).to_c_default(empty.get(), arena);
    check(dds_write(writer.get(), empty.get()), "write sertype probe");
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t si;
    if (check(dds_takecdr(reader.get(), &sd, 1, &si, 0), "take sertype probe") != 1 || sd == nullptr)
      throw VendorError("Cyclone DDS: sertype probe for " + std::string(type_.type_name) + " returned no sample", -1);
    return SerdataRef(sd);
  }

  const TypeSupport& type_;
  std::string topic_name_;
  Entity topic_;
  std::mutex scratch_mutex_;
  CSample scratch_;                  // the C sample of a write, reused so a write allocates nothing for it
  SerdataRef sertype_;  // a serdata of this type, held for its sertype; released after writer_
  Entity writer_;
};

class CycloneReader final : public detail::ReaderBackend {
 public:
  CycloneReader(dds_entity_t participant, dds_entity_t subscriber, const TypeSupport& type, const std::string& topic,
                const QosSettings& settings)
      : type_(type), topic_name_(topic), topic_(make_topic(participant, type, topic)), take_buffer_(type) {
    Qos qos;
    apply_endpoint_qos(qos.get(), settings);
    // The listener's argument is this backend's base, whole before the reader exists.
    Listener listener(static_cast<detail::ReaderBackend*>(this));
    dds_lset_data_available(listener.get(), [](dds_entity_t, void* arg) {
      static_cast<detail::ReaderBackend*>(arg)->signal()->notify();
    });
    dds_lset_subscription_matched(listener.get(), [](dds_entity_t, const dds_subscription_matched_status_t, void* arg) {
      static_cast<detail::ReaderBackend*>(arg)->matched_signal()->notify();
    });
    reader_ = Entity(dds_create_reader(subscriber, topic_.get(), qos.get(), listener.get()),
                     "create reader on '" + topic + "'");
  }

  bool take(void* sample, SampleInfo& info) override {
    std::lock_guard lock(take_mutex_);
    for (;;) {
      // Into the kept C sample, whose sequences and strings Cyclone reuses; a loan has its
      // contents freed on return, so a large sample would cost fresh memory (page faults)
      // on every take.
      void* buffers[1] = {take_buffer_.get()};
      dds_sample_info_t si;
      const int n = check(dds_take(reader_.get(), buffers, &si, 1, 1), "take on", topic_name_);
      if (n == 0) return false;
      if (si.valid_data) {
        ops_of(type_).from_c(take_buffer_.get(), sample);
        fill(si, info);
        return true;
      }
    }
  }

  bool take_serialized(std::vector<std::byte>& cdr, SampleInfo& info) override {
    std::lock_guard lock(serialized_mutex_);
    for (;;) {
      if (next_ == taken_) {
        // Many at once: a take holds the reader's history lock, which the delivering thread
        // (a local writer's) needs for every sample; taking one per call made the two take
        // turns on that lock, a context switch per sample.
        serdata_.fill(nullptr);
        next_ = 0;
        taken_ = static_cast<size_t>(check(dds_takecdr(reader_.get(), serdata_.data(), kTakeBatch, infos_.data(), 0),
                                           "take serialized on", topic_name_));
        if (taken_ == 0) return false;
      }
      ddsi_serdata* sd = std::exchange(serdata_[next_], nullptr);
      const dds_sample_info_t& si = infos_[next_++];
      if (si.valid_data) {
        cdr.resize(ddsi_serdata_size(sd));
        ddsi_serdata_to_ser(sd, 0, cdr.size(), cdr.data());
      }
      ddsi_serdata_unref(sd);
      if (si.valid_data) {
        fill(si, info);
        return true;
      }
    }
  }

  ~CycloneReader() override {
    for (size_t i = next_; i < taken_; ++i) ddsi_serdata_unref(serdata_[i]);
  }
  CycloneReader(const CycloneReader&) = delete;
  CycloneReader& operator=(const CycloneReader&) = delete;

  size_t matched_count() const override {
    dds_subscription_matched_status_t st{};
    check(dds_get_subscription_matched_status(reader_.get(), &st), "subscription matched status");
    return st.current_count;
  }

  std::vector<WriterGuid> matched_writers() const override {
    std::vector<dds_instance_handle_t> handles(16);
    for (;;) {
      // Asked with room for n, Cyclone answers how many there are, which may be more.
      const auto n = static_cast<size_t>(
          check(dds_get_matched_publications(reader_.get(), handles.data(), handles.size()), "matched publications"));
      if (n <= handles.size()) {
        handles.resize(n);
        break;
      }
      handles.resize(n);
    }
    std::vector<WriterGuid> out;
    for (const dds_instance_handle_t h : handles)
      if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_.get(), h)) {
        WriterGuid g;
        std::memcpy(g.bytes.data(), ep->key.v, 16);
        dds_builtintopic_free_endpoint(ep);
        out.push_back(g);
      }
    return out;
  }

 private:
  void fill(const dds_sample_info_t& si, SampleInfo& info) {
    info.source_stamp_ns = si.source_timestamp;
    info.receive_stamp_ns = now_ns();
    info.writer = writer_guid(si.publication_handle);
    info.sequence_number = 0;  // Cyclone 0.10 does not expose it in the sample info
  }

  WriterGuid writer_guid(dds_instance_handle_t handle) {
    std::lock_guard lock(guid_mutex_);
    auto it = guids_.find(handle);
    if (it != guids_.end()) return it->second;
    WriterGuid g;
    if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_.get(), handle)) {
      std::memcpy(g.bytes.data(), ep->key.v, 16);
      dds_builtintopic_free_endpoint(ep);
      guids_.emplace(handle, g);
    }
    return g;
  }

  const TypeSupport& type_;
  std::string topic_name_;
  Entity topic_;
  std::mutex take_mutex_;
  TakeBuffer take_buffer_;  // the C sample every take deserializes into
  std::mutex guid_mutex_;
  std::map<dds_instance_handle_t, WriterGuid> guids_;
  static constexpr uint32_t kTakeBatch = 64;
  std::mutex serialized_mutex_;  // the serialized takes below, handed out one per call
  std::array<ddsi_serdata*, kTakeBatch> serdata_{};
  std::array<dds_sample_info_t, kTakeBatch> infos_{};
  size_t next_ = 0, taken_ = 0;
  Entity reader_;  // last: deleted first, so no listener call sees a half-destroyed reader
};

}  // namespace

void apply_endpoint_qos(dds_qos_t* qos, const QosSettings& s) {
  dds_qset_reliability(qos,
                       s.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  const bool tl = s.durability == Durability::transient_local;
  dds_qset_durability(qos, tl ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  const dds_history_kind_t kind = s.history_depth == 0 ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  dds_qset_history(qos, kind, s.history_depth == 0 ? 1 : s.history_depth);
  if (tl)
    dds_qset_durability_service(qos, 0, kind, s.history_depth == 0 ? 1 : s.history_depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  if (s.liveliness_lease.count() > 0)
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(s.liveliness_lease.count()));
  const bool exclusive = s.ownership == Ownership::exclusive;
  dds_qset_ownership(qos, exclusive ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
  if (exclusive) dds_qset_ownership_strength(qos, s.ownership_strength);
  // A writer going away only unregisters its instances: a disposed instance stays its owner's
  // for a reader that follows the specification strictly (Fast DDS), so the next writer of
  // equal strength (a restarted service) would never be taken.
  if (exclusive) dds_qset_writer_data_lifecycle(qos, false);
}

std::unique_ptr<detail::WriterBackend> make_writer(dds_entity_t participant, dds_entity_t publisher,
                                                   const TypeSupport& type, const std::string& topic_name,
                                                   const QosSettings& qos, detail::EndpointMode mode) {
  auto w = std::make_unique<CycloneWriter>(participant, publisher, type, topic_name, qos);
  // The sertype probe creates endpoints (milliseconds): here, not in a player's first timed write.
  if (mode == detail::EndpointMode::serialized) w->prepare_serialized();
  return w;
}

std::unique_ptr<detail::ReaderBackend> make_reader(dds_entity_t participant, dds_entity_t subscriber,
                                                   const TypeSupport& type, const std::string& topic_name,
                                                   const QosSettings& qos, detail::EndpointMode) {
  return std::make_unique<CycloneReader>(participant, subscriber, type, topic_name, qos);
}

}  // namespace bus::cyclone
