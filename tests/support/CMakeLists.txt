# Test-only support code shared by the test binaries: the in-memory file
# system that fails and loses power on demand (fault_injecting_file_system.h),
# and the DDS domain ids of a test binary (test_domain.h, a header).
swarmproof_component(NAME fault_fs KIND STATIC TESTONLY
  SRCS fault_injecting_file_system.cc
  DEPS platform util)
