find_package(benchmark REQUIRED)
# Table 1's costs (G, P, V, memory) against the SHA-256 limit.
# And the encoding of a 10^6-operation mission against parsing and hashing it.
swarmproof_component(NAME swarmproof_bench KIND EXECUTABLE
  SRCS merkle_bench.cc mission_encode_figure.cc
  DEPS mission sync merkle crypto util
  EXTERNAL benchmark::benchmark nlohmann_json::nlohmann_json)
# Proof query round trip over DDS between two processes; run it through
# tools/bench/dds_rtt.sh, which compares it with ddsperf.
swarmproof_component(NAME swarmproof_dds_bench KIND EXECUTABLE
  SRCS dds_rtt_bench.cc
  DEPS dds trust sync mission merkle crypto util
  EXTERNAL CLI11::CLI11 nlohmann_json::nlohmann_json)
