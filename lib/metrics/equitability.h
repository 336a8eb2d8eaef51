// Shannon's equitability I_e (Materials and Methods, "Information
// diversity"): how evenly the operations a mission needed were performed
// across the S robots that took part. p_i = operations robot i performed / n,
// I = -sum p_i ln p_i, I_e = I / ln S. 1 means every robot performed the same
// number; values near 0 mean one robot did nearly everything.
#ifndef SWARMPROOF_METRICS_EQUITABILITY_H_
#define SWARMPROOF_METRICS_EQUITABILITY_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

namespace swarmproof {

// NaN when S < 2 (ln S = 0: evenness is undefined for one robot) or when no
// operation was performed.
inline double ShannonEquitability(std::span<const uint64_t> performed_per_robot) {
  const size_t s = performed_per_robot.size();
  uint64_t n = 0;
  for (uint64_t k : performed_per_robot) n += k;
  if (s < 2 || n == 0) return std::numeric_limits<double>::quiet_NaN();
  double index = 0;
  for (uint64_t k : performed_per_robot) {
    if (k == 0) continue;
    const double p = static_cast<double>(k) / static_cast<double>(n);
    index -= p * std::log(p);
  }
  return index / std::log(static_cast<double>(s));
}

}  // namespace swarmproof

#endif  // SWARMPROOF_METRICS_EQUITABILITY_H_
