#include "daemon/swarmd/drop_counter.h"

#include <spdlog/spdlog.h>

namespace swarmproof {

void DropCounter::Garbled(uint64_t n, const std::string& what, const std::string& why, uint64_t wall_ms) {
  garbled_ += n;
  if (garbled_logs_[what].Allow(wall_ms)) {
    spdlog::warn("dropped {} garbled {} sample(s) ({} garbled so far): {}", n, what, garbled_, why);
  }
}

void DropCounter::Refused(uint64_t n, const std::string& what, const std::string& why, uint64_t wall_ms) {
  refused_ += n;
  if (refused_log_.Allow(wall_ms)) {
    spdlog::warn("dropped {} unauthenticated {} sample(s) ({} in all so far): {}", n, what, refused_, why);
  }
}

}  // namespace swarmproof
