// Writers and readers made by contract: the QoS and partitions of each wire
// type's row in platform/dds/topics.h (WireTraits<T>::kContract), so that no
// program states them by hand and two sides of one topic cannot disagree.
//
//   auto writer = ContractWriter(*beacon_topic, Place{.cell_x = 1, .cell_y = 2});  // in cell.1.2
//   auto reader = ContractReader(*beacon_topic, Place{.cell_x = 1, .cell_y = 2});  // the 3 x 3 around it
//   writer->Repartition(WriterPartitions<swarmproof_wire_Beacon>(new_place));      // on moving
//
// Invariant: a writer and a reader of type T made here at places whose
// partitions overlap match (same QoS on both sides); see
// tests/platform/dds/contract_test.cc.
#ifndef SWARMPROOF_PLATFORM_DDS_CONTRACT_H_
#define SWARMPROOF_PLATFORM_DDS_CONTRACT_H_

#include <optional>
#include <string>

#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "util/result.h"

namespace swarmproof::dds {

// The QoS of type T's writers and readers.
template <typename T>
Qos ContractQos() {
  return Qos::Of(WireTraits<T>::kContract.qos);
}

// A writer of T owned by someone at `place`.
template <typename T>
Result<Writer<T>> ContractWriter(const Topic<T>& topic, const Place& place = {}) {
  return Writer<T>::Create(topic, WriterPartitions<T>(place), ContractQos<T>());
}

// A reader of T owned by someone at `place`.
template <typename T>
Result<Reader<T>> ContractReader(const Topic<T>& topic, const Place& place = {}) {
  return Reader<T>::Create(topic, ReaderPartitions<T>(place), ContractQos<T>());
}

// Keeps a made entity in `slot`, or says which one could not be made:
//   if (Status s = Emplace(writer_, ContractWriter(*topic_), "beacon writer"); !s.ok()) return s;
template <typename T>
Status Emplace(std::optional<T>& slot, Result<T> made, const char* what) {
  if (!made.ok()) return Error{std::string(what) + ": " + made.error()};
  slot.emplace(std::move(made).value());
  return OkStatus();
}

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_CONTRACT_H_
