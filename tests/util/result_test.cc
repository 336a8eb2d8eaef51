// Result and Error (lib/util/result.h): the code of a failure is read back
// from a Result and a Status, survives being wrapped in more context, and an
// Error made the old way, from a message alone, is kUnspecified.
#include "util/result.h"

#include <gtest/gtest.h>

namespace swarmproof {
namespace {

Result<int> Parse(bool good) {
  if (!good) return Error::InvalidArgument("not a number");
  return 7;
}

Status Load(ErrorCode code) { return Error{"load failed", code}; }

TEST(ResultTest, TheCodeOfAFailureIsReadBack) {
  EXPECT_EQ(*Parse(true), 7);
  const Result<int> bad = Parse(false);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(bad.error(), "not a number");
  EXPECT_TRUE(bad.Is(ErrorCode::kInvalidArgument));
  EXPECT_FALSE(bad.Is(ErrorCode::kCorruption));
  EXPECT_FALSE(Parse(true).Is(ErrorCode::kInvalidArgument)) << "a value is no failure of any kind";
  for (ErrorCode c : {ErrorCode::kCorruption, ErrorCode::kIoError, ErrorCode::kNotFound, ErrorCode::kMismatch}) {
    EXPECT_EQ(Load(c).code(), c);
  }
}

TEST(ResultTest, EachConstructorGivesItsCode) {
  EXPECT_EQ(Error::InvalidArgument("m").code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(Error::Corruption("m").code, ErrorCode::kCorruption);
  EXPECT_EQ(Error::IoError("m").code, ErrorCode::kIoError);
  EXPECT_EQ(Error::NotFound("m").code, ErrorCode::kNotFound);
  EXPECT_EQ(Error::Mismatch("m").code, ErrorCode::kMismatch);
  EXPECT_EQ(Error{"m"}.code, ErrorCode::kUnspecified);
  EXPECT_EQ(Error::Mismatch("m").message, "m");
}

TEST(ResultTest, WrappingKeepsTheCode) {
  const Status s = Error::IoError("cannot read: Input/output error");
  const Error wrapped = s.failure().Wrapped("state.bin: ", " (left alone)");
  EXPECT_EQ(wrapped.message, "state.bin: cannot read: Input/output error (left alone)");
  EXPECT_EQ(wrapped.code, ErrorCode::kIoError);
  // Into a Result of another type, as on the way up a call chain.
  const Result<std::string> up = wrapped;
  EXPECT_EQ(up.code(), ErrorCode::kIoError);
}

TEST(ResultTest, EveryCodeHasAName) {
  EXPECT_EQ(ErrorCodeName(ErrorCode::kCorruption), "corruption");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kIoError), "I/O error");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kNotFound), "not found");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kMismatch), "mismatch");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kInvalidArgument), "invalid argument");
  EXPECT_EQ(ErrorCodeName(ErrorCode::kUnspecified), "error");
}

// The macros pass the first failure up as it is, code and message, and go
// on when each step succeeds.
Status TwoLoads(ErrorCode first, ErrorCode second, int* steps) {
  SWARMPROOF_RETURN_IF_ERROR(first == ErrorCode::kUnspecified ? OkStatus() : Load(first));
  ++*steps;
  SWARMPROOF_RETURN_IF_ERROR(second == ErrorCode::kUnspecified ? OkStatus() : Load(second));
  ++*steps;
  return OkStatus();
}

Result<int> Doubled(bool good) {
  SWARMPROOF_ASSIGN_OR_RETURN(const int n, Parse(good));
  SWARMPROOF_ASSIGN_OR_RETURN(int again, Parse(true));
  return n + again;
}

TEST(ResultTest, TheMacrosPassTheFirstFailureUpWithItsCode) {
  int steps = 0;
  EXPECT_TRUE(TwoLoads(ErrorCode::kUnspecified, ErrorCode::kUnspecified, &steps).ok());
  EXPECT_EQ(steps, 2);
  steps = 0;
  const Status s = TwoLoads(ErrorCode::kCorruption, ErrorCode::kIoError, &steps);
  EXPECT_TRUE(s.Is(ErrorCode::kCorruption));
  EXPECT_EQ(s.error(), "load failed");
  EXPECT_EQ(steps, 0) << "nothing after the first failure runs";
  steps = 0;
  EXPECT_TRUE(TwoLoads(ErrorCode::kUnspecified, ErrorCode::kNotFound, &steps).Is(ErrorCode::kNotFound));
  EXPECT_EQ(steps, 1);
  ASSERT_TRUE(Doubled(true).ok());
  EXPECT_EQ(*Doubled(true), 14);
  EXPECT_TRUE(Doubled(false).Is(ErrorCode::kInvalidArgument));
  EXPECT_EQ(Doubled(false).error(), "not a number");
}

}  // namespace
}  // namespace swarmproof
