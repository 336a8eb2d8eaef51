// SweepCrashes: a durable write crashed at every one of its steps, and the
// disk brought back in every state a power loss allows there
// (fault_injecting_file_system.h), each then handed to a check that reopens
// it through the real code. Test-only.
#ifndef SWARMPROOF_TESTS_SUPPORT_CRASH_SWEEP_H_
#define SWARMPROOF_TESTS_SUPPORT_CRASH_SWEEP_H_

#include <cstdint>
#include <functional>
#include <string>

#include "tests/support/fault_injecting_file_system.h"

namespace swarmproof::test_support {

struct CrashPoint {
  uint64_t step;         // the step that did not happen; == steps: none did not
  uint64_t steps;        // how many the write takes when nothing fails
  bool write_succeeded;  // what the write returned before the power went
  std::string outcome;   // DescribeOutcome of the state brought back
  // "crash at step 3 of 6 (write failed), data of node 4 torn, ...": for failure messages.
  std::string Describe() const {
    return "crash at step " + std::to_string(step) + " of " + std::to_string(steps) +
           (write_succeeded ? " (write returned OK)" : " (write failed)") + "; " + outcome;
  }
};

struct SweepCounts {
  uint64_t steps = 0;     // of the write, uncrashed
  uint64_t checked = 0;   // disks handed to the check
};

// prepare(fs) sets up the disk before the write (its changes are then made
// durable: it happened long before); write(fs) is the write; check(fs, at)
// looks at the disk brought back. prepare and write must do the same each
// time they are called.
inline SweepCounts SweepCrashes(const std::function<void(FaultInjectingFileSystem&)>& prepare,
                                const std::function<Status(FaultInjectingFileSystem&)>& write,
                                const std::function<void(FaultInjectingFileSystem&, const CrashPoint&)>& check) {
  SweepCounts counts;
  {
    FaultInjectingFileSystem fs;
    prepare(fs);
    fs.Settle();
    (void)write(fs);
    counts.steps = fs.steps();
  }
  // step == steps: the write ran to its end, and the power went after it.
  for (uint64_t step = 0; step <= counts.steps; ++step) {
    FaultInjectingFileSystem probe;
    prepare(probe);
    probe.Settle();
    probe.CrashAtStep(step);
    const bool ok = write(probe).ok();
    const uint64_t outcomes = probe.PowerLossOutcomes();
    for (uint64_t k = 0; k < outcomes; ++k) {
      FaultInjectingFileSystem fs;
      prepare(fs);
      fs.Settle();
      fs.CrashAtStep(step);
      (void)write(fs);
      CrashPoint at{step, counts.steps, ok, fs.DescribeOutcome(k)};
      fs.PowerLoss(k);
      check(fs, at);
      ++counts.checked;
    }
  }
  return counts;
}

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_SUPPORT_CRASH_SWEEP_H_
