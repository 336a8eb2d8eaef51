// The outsider: an attacker on the swarm's DDS domain, for the adversarial
// tests (tests/outsider/outsider_test.py). It speaks the wire types and the
// topics' contract like any participant but holds no key the operator
// issued (only `insider` does: a real credential used where its role may not
// go, or after its revocation), so everything it writes must be dropped at
// the trust boundary (platform/dds/sealed_codec.h) without slowing the
// swarm down.
//
// This header: one topic's writer (and reader, for the attacks that listen)
// in every partition the swarm under attack uses, the forged seals, and the
// tally printed at the end.
//
// Thread-safety: none; one thread drives everything.
#ifndef SWARMPROOF_TESTS_OUTSIDER_OUTSIDER_H_
#define SWARMPROOF_TESTS_OUTSIDER_OUTSIDER_H_

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "util/result.h"

namespace swarmproof::outsider {

// What is attacked: the domain, the swarm's size (robots have ids and
// serials 1..robots, the bridge serial robots + 1, as `swarmctl run`
// enrolls them) and the mission's size (how many operations to claim).
struct Target {
  uint32_t domain = 0;
  uint32_t robots = 4;
  uint64_t operations = 4;
  uint64_t bridge_serial() const { return robots + 1; }
};

// Every partition of `rule` that the swarm can be heard in: all the cells
// around the arena (a robot listens to the 3 x 3 cells around its own, so
// the outsider writes in each), every robot's own partition, or the one
// partition of kMission and kStatus.
std::vector<std::string> EveryPartition(dds::PartitionRule rule, const Target& target);

// A writer of T in all of T's partitions, and, when listening, a reader.
template <typename T>
struct Pipe {
  std::optional<dds::Topic<T>> topic;  // declared first: outlives the endpoints
  std::optional<dds::Writer<T>> writer;
  std::optional<dds::Reader<T>> reader;

  static Result<Pipe> Open(const dds::Participant& p, const Target& target, bool listen) {
    Pipe pipe;
    auto topic = dds::Topic<T>::Create(p);
    if (!topic.ok()) return Error{topic.error()};
    pipe.topic.emplace(std::move(topic).value());
    const auto partitions = EveryPartition(dds::WireTraits<T>::kContract.partitions, target);
    auto writer = dds::Writer<T>::Create(*pipe.topic, partitions, dds::ContractQos<T>());
    if (!writer.ok()) return Error{writer.error()};
    pipe.writer.emplace(std::move(writer).value());
    if (listen) {
      auto reader = dds::Reader<T>::Create(*pipe.topic, partitions, dds::ContractQos<T>());
      if (!reader.ok()) return Error{reader.error()};
      pipe.reader.emplace(std::move(reader).value());
    }
    return pipe;
  }
};

// A DDS sequence over `v`'s storage (the sample only borrows it).
template <typename Seq, typename E>
Seq Borrow(std::vector<E>& v) {
  Seq s{};
  s._maximum = s._length = static_cast<uint32_t>(v.size());
  s._buffer = v.empty() ? nullptr : v.data();
  s._release = false;
  return s;
}

// Samples written and failed, by kind: the one-line JSON summary.
class Tally {
 public:
  void Count(const std::string& kind, const Status& s);
  void Note(const std::string& key, uint64_t value) { notes_[key] = value; }
  std::string Json(const std::string& attack, double seconds) const;
  uint64_t total() const;

 private:
  std::map<std::string, uint64_t> written_;
  std::map<std::string, uint64_t> failed_;
  std::map<std::string, uint64_t> notes_;
  std::string last_error_;
};

// Set by SIGTERM and SIGINT (main installs the handler): the attack ends
// early, and the summary is still printed.
inline volatile std::sig_atomic_t g_stop = 0;

// Calls step() every `period` until `duration` has passed or g_stop is set
// (with period zero: as fast as step returns).
template <typename Step>
void Every(std::chrono::milliseconds period, std::chrono::milliseconds duration, Step&& step) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + duration;
  auto next = Clock::now();
  while (Clock::now() < end && !g_stop) {
    step();
    next += period;
    if (period.count() > 0) std::this_thread::sleep_until(std::min(next, end));
  }
}

// Random bytes, no secret: the outsider's guesses at tags and boxes.
class Noise {
 public:
  Noise() : rng_(std::random_device{}()) {}
  std::vector<uint8_t> Bytes(size_t n);
  uint64_t Next() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

// Unix time now, ms: forged sessions look like ones started now.
uint64_t NowUnixMs();

}  // namespace swarmproof::outsider

#endif  // SWARMPROOF_TESTS_OUTSIDER_OUTSIDER_H_
