// What the in-process experiment commands (experiment_command.cc,
// attack_command.cc) share: list options like "1-16" or "2,4,8", and the
// summary statistics they print.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_EXPERIMENT_STATS_H_
#define SWARMPROOF_TOOLS_SWARMCTL_EXPERIMENT_STATS_H_

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof::swarmctl {

// "1-16", "2,4,8", "16-28", "3": each value in [min, max].
inline Result<std::vector<uint64_t>> ParseList(const std::string& text, const char* what, uint64_t min, uint64_t max) {
  std::vector<uint64_t> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      // stoull would take "-5" as 2^64 - 5.
      if (part.empty() || part.find_first_not_of("0123456789-") != std::string::npos || part[0] == '-') {
        throw std::invalid_argument("sign");
      }
      const auto dash = part.find('-');
      if (dash == std::string::npos) {
        out.push_back(std::stoull(part));
      } else {
        const uint64_t a = std::stoull(part.substr(0, dash)), b = std::stoull(part.substr(dash + 1));
        if (b < a || b - a > 10000) throw std::invalid_argument("range");
        for (uint64_t v = a; v <= b; ++v) out.push_back(v);
      }
    } catch (const std::exception&) {
      return Error{std::string("--") + what + ": \"" + text + "\" is not a list like 1-16 or 2,4,8"};
    }
  }
  if (out.empty()) return Error{std::string("--") + what + " is empty"};
  for (uint64_t v : out) {
    if (v < min || v > max) {
      return Error{std::string("--") + what + ": " + std::to_string(v) + " is outside " + std::to_string(min) + ".." +
                   std::to_string(max)};
    }
  }
  return out;
}

inline double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

// Sample standard deviation; NaN below two values.
inline double Sd(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// For CSV cells: empty for NaN.
inline std::string Num(double x) {
  if (std::isnan(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_EXPERIMENT_STATS_H_
