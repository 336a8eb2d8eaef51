#include "view/origin.h"

#include <gtest/gtest.h>

namespace swarmproof::view {
namespace {

TEST(OriginTest, LoopbackServerAnswersItsOwnNamesAndOrigin) {
  const OriginPolicy p = PolicyFor("127.0.0.1", 8080);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", std::nullopt), OriginVerdict::kAllowed);
  EXPECT_EQ(CheckRequest(p, "LOCALHOST:8080", std::nullopt), OriginVerdict::kAllowed);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", "http://127.0.0.1:8080"), OriginVerdict::kAllowed);
  EXPECT_EQ(CheckRequest(p, "localhost:8080", "http://localhost:8080"), OriginVerdict::kAllowed);
}

TEST(OriginTest, RefusesOtherOriginsAndReboundNames) {
  const OriginPolicy p = PolicyFor("127.0.0.1", 8080);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", "http://evil.example"), OriginVerdict::kForeignOrigin);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", "null"), OriginVerdict::kForeignOrigin);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", "http://localhost:8080"), OriginVerdict::kForeignOrigin);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8080", "https://127.0.0.1:8080"), OriginVerdict::kForeignOrigin);
  EXPECT_EQ(CheckRequest(p, "127.0.0.1:8081", std::nullopt), OriginVerdict::kBadHost);
  EXPECT_EQ(CheckRequest(p, "evil.example:8080", "http://evil.example:8080"), OriginVerdict::kBadHost);
  EXPECT_EQ(CheckRequest(p, "", std::nullopt), OriginVerdict::kBadHost);
}

TEST(OriginTest, AnyHostOnEveryInterfaceButTheOriginMustMatchIt) {
  const OriginPolicy p = PolicyFor("0.0.0.0", 9000);
  EXPECT_TRUE(p.hosts.empty());
  EXPECT_EQ(CheckRequest(p, "192.168.1.5:9000", "http://192.168.1.5:9000"), OriginVerdict::kAllowed);
  EXPECT_EQ(CheckRequest(p, "192.168.1.5:9000", "http://other:9000"), OriginVerdict::kForeignOrigin);
  const OriginPolicy v6 = PolicyFor("::1", 9000);
  EXPECT_EQ(CheckRequest(v6, "[::1]:9000", std::nullopt), OriginVerdict::kAllowed);
  EXPECT_EQ(CheckRequest(v6, "localhost:9000", std::nullopt), OriginVerdict::kAllowed);
}

}  // namespace
}  // namespace swarmproof::view
