// Must: the value of a Result a test cannot go on without. A failed Result is
// reported as a test failure with its message, and the test binary stops:
// nothing after it would make sense, and the log stays readable.
#ifndef SWARMPROOF_TESTS_SUPPORT_MUST_H_
#define SWARMPROOF_TESTS_SUPPORT_MUST_H_

#include <gtest/gtest.h>

#include <cstdlib>
#include <utility>

#include "util/result.h"

namespace swarmproof {

template <typename T>
T Must(Result<T> result) {
  if (!result.ok()) {
    ADD_FAILURE() << result.error();
    std::abort();
  }
  return std::move(result).value();
}

}  // namespace swarmproof

#endif  // SWARMPROOF_TESTS_SUPPORT_MUST_H_
