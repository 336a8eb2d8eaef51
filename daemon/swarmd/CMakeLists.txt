# The daemon as a library, so that the test-only tampered daemon
# (tests/tampered-robot) is the same daemon with another robot inside.
swarmproof_component(NAME swarmd KIND STATIC
  SRCS daemon.cc state_store.cc command_line.cc tree_distribution.cc drop_counter.cc record_book.cc status_reporter.cc peer_link.cc bridge_link.cc
  DEPS dds platform receipt trust robot sync mission crypto util
  EXTERNAL spdlog::spdlog CLI11::CLI11)
add_executable(swarmd main.cc)
target_link_libraries(swarmd PRIVATE swarmproof_swarmd)
