# The operator's tools: swarmctl, and the benchmark programs.
add_subdirectory(swarmctl)
if(SWARMPROOF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
