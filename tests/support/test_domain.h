// The DDS domain ids of one test binary. tests/CMakeLists.txt hands every
// test that uses DDS a block of ids of its own (swarmproof_allocate_domains)
// and compiles its first id in as SWARMPROOF_TEST_DOMAIN_BASE, so ctest can
// run every test at once and no two share a domain, by ctest or by hand.
#ifndef SWARMPROOF_TESTS_SUPPORT_TEST_DOMAIN_H_
#define SWARMPROOF_TESTS_SUPPORT_TEST_DOMAIN_H_

#include <cstdint>

#ifndef SWARMPROOF_TEST_DOMAIN_BASE
#error "link the test with swarmproof_test(... DOMAINS n) to get a block of DDS domain ids"
#endif
#ifndef SWARMPROOF_TEST_DOMAIN_COUNT
#error "link the test with swarmproof_test(... DOMAINS n) to get a block of DDS domain ids"
#endif

namespace swarmproof {

// The k-th domain id of this binary's block.
// REQUIRES: k < SWARMPROOF_TEST_DOMAIN_COUNT (checked at compile time where k is constant)
consteval uint32_t TestDomain(uint32_t k) {
  if (k >= SWARMPROOF_TEST_DOMAIN_COUNT) throw "domain offset beyond this test's block: raise DOMAINS";
  return SWARMPROOF_TEST_DOMAIN_BASE + k;
}

}  // namespace swarmproof

#endif  // SWARMPROOF_TESTS_SUPPORT_TEST_DOMAIN_H_
