// The bridge's side of the DDS contract with swarmd: which topic travels in
// which partition with which QoS. swarmd must use the same presets (a
// reliable reader does not match a best-effort writer), so both sides take
// them from here (or from the identical calls in platform/dds/topics.h).
//
//   Perception     bridge -> robot N   partition RobotPartition(N)  Reliable(8)
//   MotionCommand  robot N -> bridge   partition RobotPartition(N)  Reliable(8)
//   WorldStatus    bridge -> anyone    partition kStatusPartition   BestEffortLatest
//
// Invariant: a Perception writer lives in exactly one robot's partition, so
// what the bridge writes for robot N can only reach robot N's readers.
// Header-only and free of bridge state, so that swarmd could include it.
#ifndef SWARMPROOF_SIM_BRIDGE_BRIDGE_TOPICS_H_
#define SWARMPROOF_SIM_BRIDGE_BRIDGE_TOPICS_H_

#include <string>
#include <vector>

#include "platform/dds/entities.h"
#include "platform/dds/topics.h"

namespace swarmproof::bridge {

// Per-robot partitions: one robot, one partition, both directions.
inline std::vector<std::string> RobotPartitions(RobotId robot) { return {dds::RobotPartition(robot)}; }
inline std::vector<std::string> StatusPartitions() { return {dds::kStatusPartition}; }

// Reliable, keep the last 8 per instance (instances are keyed by robot): in
// lockstep at most one Perception per robot is outstanding, so 8 is ample;
// in real time a robot that falls behind only needs the newest anyway.
inline dds::Qos PerceptionQos() { return dds::Qos::Reliable(8); }
inline dds::Qos MotionCommandQos() { return dds::Qos::Reliable(8); }
// The world's clock for observers (swarmctl run): only the latest matters.
inline dds::Qos WorldStatusQos() { return dds::Qos::BestEffortLatest(); }

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_BRIDGE_TOPICS_H_
