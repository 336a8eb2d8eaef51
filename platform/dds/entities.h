// RAII wrappers over Cyclone DDS's C API, for what swarmd needs: a domain
// pinned to the configured network, topics of the generated wire types,
// writers and readers in named partitions with the three QoS presets the
// protocol uses, and a wait set over several readers.
//
// (Programs make their writers and readers by contract, platform/dds/
// contract.h; the presets here are for tests of the wrappers themselves.)
//
//   Domain d = Domain::CreateOrDie(domain_id);         // loopback by default
//   auto topic = Topic<swarmproof_wire_Beacon>::Create(d.participant());
//   auto writer = Writer<swarmproof_wire_Beacon>::Create(*topic, {"cell.1.1"}, Qos::BestEffortLatest());
//   auto reader = Reader<swarmproof_wire_Beacon>::Create(*topic, NeighbourhoodPartitions(1, 1),
//                                                        Qos::BestEffortLatest());
//   writer->Write(sample);
//   reader->TakeEach(16, [](const swarmproof_wire_Beacon& b) { ... });   // zero-copy
//
// Invariants:
//   - Every domain is created by Domain::Create from CycloneConfigXml(), so
//     no entity here can bring up Cyclone's default configuration (which
//     multicasts on the first non-loopback interface). Participants exist
//     only through a Domain, so none can create a default domain implicitly.
//   - Each wrapper owns its entity and deletes it, with its children, when
//     destroyed; deleting a parent (the Domain) deletes everything under it.
//     REQUIRES of every user: the Domain outlives all entities made from it,
//     and a Topic outlives the writers and readers made on it.
//   - Cyclone 0.10.2 cannot change the partitions of an existing publisher or
//     subscriber, so Repartition() makes a new publisher + writer (subscriber
//     + reader) in the new partitions, then deletes the old one ("make before
//     break": on failure the old one stays). The new writer or reader must be
//     discovered again (10 to 30 ms on loopback): a volatile sample written
//     in that window may be lost. Readers in the old partitions see the old
//     writer's instances disposed, and deleting a reliable writer may wait up
//     to Cyclone's linger time (1 s) for acknowledgements.
//
// Thread-safety: Cyclone's C API is thread-safe, these wrappers are not: use
// one wrapper object from one thread at a time (different objects from
// different threads is fine). WaitSet::Wake() may be called from any thread.
#ifndef SWARMPROOF_PLATFORM_DDS_ENTITIES_H_
#define SWARMPROOF_PLATFORM_DDS_ENTITIES_H_

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "platform/dds/config.h"
#include "platform/dds/topics.h"
#include "util/result.h"

namespace swarmproof::dds {

// "dds_write(swarmproof_Beacon): Bad Parameter", for a negative return code.
Error DdsError(std::string_view call, dds_return_t rc);

// Owns one entity handle (> 0) or none (0) and deletes it, with all its
// children, when destroyed or reset. Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { Reset(); }

  dds_entity_t get() const { return handle_; }
  void Reset();

 private:
  dds_entity_t handle_ = 0;
};

// One DDS participant: a robot's presence in the domain. Made by a Domain.
class Participant {
 public:
  dds_entity_t handle() const { return entity_.get(); }
  uint32_t domain_id() const { return domain_id_; }

 private:
  friend class Domain;
  Participant(Entity entity, uint32_t domain_id) : entity_(std::move(entity)), domain_id_(domain_id) {}
  Entity entity_;
  uint32_t domain_id_;
};

// A DDS domain created from a NetworkConfig, with its first participant.
// One per domain id per process: a second Create on the same id fails; make
// more participants (e.g. several simulated robots in a test) with
// AddParticipant(). Destroying the Domain deletes all its participants.
class Domain {
 public:
  // Ports are 7400 + 250 x id, so ids above 232 do not fit in 16 bits.
  static constexpr uint32_t kMaxDomainId = 232;

  // Fails, with the reason, on an id above kMaxDomainId, a config that
  // CycloneConfigXml refuses, an id this process already created, or any
  // Cyclone error (e.g. an interface that does not exist).
  static Result<Domain> Create(uint32_t domain_id, const NetworkConfig& config = {});
  // For daemons: Create or print the reason to stderr and abort.
  static Domain CreateOrDie(uint32_t domain_id, const NetworkConfig& config = {});

  Domain(Domain&&) = default;
  Domain& operator=(Domain&&) = default;

  uint32_t id() const { return id_; }
  // The Cyclone configuration fragment the domain was created with.
  const std::string& config_xml() const { return config_xml_; }
  const Participant& participant() const { return participant_; }
  // Another participant on this domain.
  Result<Participant> AddParticipant() const;

 private:
  Domain(Entity domain, Participant participant, uint32_t id, std::string config_xml)
      : domain_(std::move(domain)), participant_(std::move(participant)), id_(id), config_xml_(std::move(config_xml)) {}
  // Declared first so that it is destroyed last (it would take the
  // participants with it anyway).
  Entity domain_;
  Participant participant_;
  uint32_t id_;
  std::string config_xml_;
};

// QoS presets for writers and readers; the same preset must be used on both
// sides (a reliable reader does not match a best-effort writer, a
// transient-local reader does not match a volatile writer), which is why the
// programs take them from each type's contract (platform/dds/topics.h,
// platform/dds/contract.h) rather than from here. Copyable.
class Qos {
 public:
  // The preset `spec` names, with its depth.
  static Qos Of(const QosSpec& spec);
  // Beacons: best effort, volatile, keep the last sample per instance (per
  // sender for keyed types): a late beacon is worthless, a newer one is due.
  static Qos BestEffortLatest();
  // Queries and replies: reliable, volatile, keep the last `depth` samples.
  // REQUIRES: depth >= 1
  static Qos Reliable(int32_t depth);
  // Announcements: reliable, transient local, keep last 1: a reader that
  // appears later still gets the last sample, while its writer lives.
  static Qos ReliableTransientLocal();

  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&&) noexcept = default;
  Qos& operator=(Qos&&) noexcept = default;

  const dds_qos_t* get() const { return qos_.get(); }

 private:
  struct Deleter {
    void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
  };
  explicit Qos(dds_qos_t* qos) : qos_(qos) {}
  std::unique_ptr<dds_qos_t, Deleter> qos_;
};

// A topic of generated type T (swarmproof_wire_Beacon, ...) on one
// participant, named WireTraits<T>::kTopicName unless told otherwise.
template <typename T>
class Topic {
 public:
  static Result<Topic> Create(const Participant& participant, std::string name = WireTraits<T>::kTopicName) {
    dds_entity_t handle =
        dds_create_topic(participant.handle(), WireTraits<T>::Descriptor(), name.c_str(), nullptr, nullptr);
    if (handle < 0) return DdsError("dds_create_topic(" + name + ")", handle);
    return Topic(Entity(handle), participant.handle(), std::move(name));
  }

  dds_entity_t handle() const { return topic_.get(); }
  dds_entity_t participant() const { return participant_; }
  const std::string& name() const { return name_; }

 private:
  Topic(Entity topic, dds_entity_t participant, std::string name)
      : topic_(std::move(topic)), participant_(participant), name_(std::move(name)) {}
  Entity topic_;
  dds_entity_t participant_;
  std::string name_;
};

// What Writer<T> and Reader<T> share: a publisher or subscriber with its
// partitions, the one writer or reader under it, and Repartition().
class Endpoint {
 public:
  enum class Kind { kWriter, kReader };

  dds_entity_t handle() const { return endpoint_; }
  const std::vector<std::string>& partitions() const { return partitions_; }
  // Writers: the readers matched now; readers: the writers matched now.
  Result<uint32_t> MatchedCount() const;
  // Recreates the publisher/subscriber and the writer/reader in
  // `partitions`; on failure the old ones remain. A reader attached to a
  // WaitSet stays attached.
  Status Repartition(std::vector<std::string> partitions);

 protected:
  static Result<Endpoint> Create(Kind kind, dds_entity_t participant, dds_entity_t topic, std::string topic_name,
                                 std::vector<std::string> partitions, Qos qos);
  const std::string& topic_name() const { return topic_name_; }

 private:
  friend class WaitSet;
  Endpoint(Kind kind, dds_entity_t participant, dds_entity_t topic, std::string topic_name, Qos qos)
      : kind_(kind),
        participant_(participant),
        topic_(topic),
        topic_name_(std::move(topic_name)),
        qos_(std::move(qos)) {}
  // The new group (publisher/subscriber) and its writer/reader.
  struct Made {
    Entity group;
    dds_entity_t endpoint;
  };
  Result<Made> Make(const std::vector<std::string>& partitions) const;
  // REQUIRES: kind_ == kReader. Attaches a read condition on the reader to
  // `waitset`; remembered so that Repartition() re-attaches.
  Status AttachTo(dds_entity_t waitset, dds_attach_t arg);

  Kind kind_;
  dds_entity_t participant_;
  dds_entity_t topic_;
  std::string topic_name_;
  Qos qos_;
  std::vector<std::string> partitions_;
  Entity group_;               // the publisher or subscriber
  dds_entity_t endpoint_ = 0;  // the writer or reader, a child of group_
  dds_entity_t waitset_ = 0;   // the WaitSet the reader is attached to, if any
  dds_attach_t attach_arg_ = 0;
};

// A writer of T in the given partitions (an empty list is DDS's default
// partition). Move-only.
template <typename T>
class Writer : public Endpoint {
 public:
  using Type = T;
  static Result<Writer> Create(const Topic<T>& topic, std::vector<std::string> partitions, Qos qos) {
    Result<Endpoint> made = Endpoint::Create(Kind::kWriter, topic.participant(), topic.handle(), topic.name(),
                                             std::move(partitions), std::move(qos));
    if (!made.ok()) return Error{made.error()};
    return Writer(std::move(made).value());
  }

  // Fails on a sample beyond a bound of the IDL (BAD_PARAMETER) or, for a
  // reliable writer, when readers did not make room within 100 ms (TIMEOUT).
  Status Write(const T& sample) {
    dds_return_t rc = dds_write(handle(), &sample);
    if (rc < 0) return DdsError("dds_write(" + topic_name() + ")", rc);
    return OkStatus();
  }

 private:
  explicit Writer(Endpoint endpoint) : Endpoint(std::move(endpoint)) {}
};

// A sample of T taken from a reader, owning the memory Cyclone allocated for
// its sequences, which it frees. Move-only.
template <typename T>
class Sample {
  static_assert(std::is_trivially_copyable_v<T>, "generated wire types are plain C structs");

 public:
  // Takes over the buffers `sample` points to; the caller must forget them.
  explicit Sample(const T& sample) : value_(sample) {}
  Sample(Sample&& other) noexcept : value_(other.value_) { std::memset(&other.value_, 0, sizeof(T)); }
  Sample& operator=(Sample&& other) noexcept {
    if (this != &other) {
      Free();
      value_ = other.value_;
      std::memset(&other.value_, 0, sizeof(T));
    }
    return *this;
  }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;
  ~Sample() { Free(); }

  const T& value() const { return value_; }
  const T& operator*() const { return value_; }
  const T* operator->() const { return &value_; }

 private:
  // All-zero contents (a moved-from sample) have nothing to free.
  void Free() { dds_sample_free(&value_, WireTraits<T>::Descriptor(), DDS_FREE_CONTENTS); }
  T value_;
};

// A reader of T in the given partitions. Move-only. Takes skip "invalid"
// samples (instance state changes such as a writer going away, which carry
// no data).
template <typename T>
class Reader : public Endpoint {
 public:
  using Type = T;
  static Result<Reader> Create(const Topic<T>& topic, std::vector<std::string> partitions, Qos qos) {
    Result<Endpoint> made = Endpoint::Create(Kind::kReader, topic.participant(), topic.handle(), topic.name(),
                                             std::move(partitions), std::move(qos));
    if (!made.ok()) return Error{made.error()};
    return Reader(std::move(made).value());
  }

  // Takes up to `max` samples and calls visit(const T&) on each, in order,
  // while Cyclone lends them: no copy. The reference is valid only during
  // the call. Returns the number visited.
  // REQUIRES: max >= 1
  template <typename Visit>
  Result<size_t> TakeEach(size_t max, Visit&& visit) {
    std::vector<void*> loaned(max, nullptr);  // null first entry: "lend me"
    std::vector<dds_sample_info_t> infos(max);
    dds_return_t n = dds_take(handle(), loaned.data(), infos.data(), max, static_cast<uint32_t>(max));
    if (n < 0) return DdsError("dds_take(" + topic_name() + ")", n);
    // Return the loan even if visit throws.
    struct LoanReturner {
      dds_entity_t reader;
      void** samples;
      int32_t count;
      ~LoanReturner() {
        if (count > 0) dds_return_loan(reader, samples, count);
      }
    } returner{handle(), loaned.data(), n};
    size_t visited = 0;
    for (int32_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      visit(*static_cast<const T*>(loaned[i]));
      ++visited;
    }
    return visited;
  }

  // Takes up to `max` samples, each owning its memory.
  // REQUIRES: max >= 1
  Result<std::vector<Sample<T>>> Take(size_t max) {
    std::vector<T> storage(max);  // zeroed: empty sequences that Cyclone fills
    std::vector<void*> pointers(max);
    for (size_t i = 0; i < max; ++i) pointers[i] = &storage[i];
    std::vector<dds_sample_info_t> infos(max);
    dds_return_t n = dds_take(handle(), pointers.data(), infos.data(), max, static_cast<uint32_t>(max));
    if (n < 0) return DdsError("dds_take(" + topic_name() + ")", n);
    std::vector<Sample<T>> samples;
    samples.reserve(static_cast<size_t>(n));
    for (int32_t i = 0; i < n; ++i) {
      Sample<T> sample(storage[i]);  // owns what Cyclone put there, valid or not
      if (infos[i].valid_data) samples.push_back(std::move(sample));
    }
    return samples;
  }

 private:
  explicit Reader(Endpoint endpoint) : Endpoint(std::move(endpoint)) {}
};

// Waits for data on several readers at once.
class WaitSet {
 public:
  static Result<WaitSet> Create(const Participant& participant);

  // Wait() returns when `reader` holds data. A reader survives Repartition()
  // attached. Destroying the reader detaches it.
  // REQUIRES: reader is not attached to any WaitSet yet; reader was made on
  // this WaitSet's participant.
  template <typename T>
  Status Attach(Reader<T>& reader) {
    return AttachReader(reader);
  }
  // Blocks until an attached reader holds data, Wake() is called or
  // `timeout` passes. Returns the number of attached readers holding data
  // (0 on timeout or Wake()).
  Result<size_t> Wait(std::chrono::milliseconds timeout);
  // Makes a current or the next Wait() return. Thread-safe.
  Status Wake();

 private:
  WaitSet(Entity waitset, Entity wake) : waitset_(std::move(waitset)), wake_(std::move(wake)) {}
  // The attach argument of the wake condition; readers get 1, 2, ...
  static constexpr dds_attach_t kWakeArg = 0;
  Status AttachReader(Endpoint& reader);
  Entity waitset_;
  Entity wake_;  // a guard condition
  size_t attached_ = 0;
};

// Polls until endpoint.MatchedCount() >= at_least or `timeout` passes; true
// iff matched. For tests and start-up ("is anyone listening yet?").
template <typename E>
bool WaitForMatched(const E& endpoint, uint32_t at_least, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    Result<uint32_t> matched = endpoint.MatchedCount();
    if (matched.ok() && *matched >= at_least) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_ENTITIES_H_
