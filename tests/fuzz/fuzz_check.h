// What a harness does when an invariant breaks: it says which one, on
// stderr, and aborts, which libFuzzer reports as a crash and saves the input
// that caused it (tools/fuzz.sh prints its path).
#ifndef SWARMPROOF_TESTS_FUZZ_FUZZ_CHECK_H_
#define SWARMPROOF_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace swarmproof::fuzz {

[[noreturn]] inline void Fail(const char* file, int line, const char* condition, std::string_view what) {
  std::fprintf(stderr, "%s:%d: invariant broken: %s (%.*s)\n", file, line, condition, static_cast<int>(what.size()),
               what.data());
  std::abort();
}

}  // namespace swarmproof::fuzz

#define FUZZ_CHECK(condition, what)                                          \
  do {                                                                       \
    if (!(condition)) ::swarmproof::fuzz::Fail(__FILE__, __LINE__, #condition, (what)); \
  } while (0)

namespace swarmproof::fuzz {

// Every refusal must be a clear error: one non-empty line.
inline void CheckRefusal(const std::string& error) {
  FUZZ_CHECK(!error.empty() && error.find('\n') == std::string::npos, error);
}

}  // namespace swarmproof::fuzz

#endif  // SWARMPROOF_TESTS_FUZZ_FUZZ_CHECK_H_
