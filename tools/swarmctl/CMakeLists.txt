# swarmctl, the operator's CLI: missions and trees, keys, pushing and
# watching a swarm, running one (swarmd and sim-bridge processes), the
# in-process experiments and attacks, the audit, Table 1.
swarmproof_component(NAME swarmctl KIND EXECUTABLE
  SRCS main.cc mission_io.cc mission_commands.cc bench_table1.cc key_commands.cc swarm_commands.cc run_command.cc
       run_picture.cc experiment_command.cc attack_command.cc audit_command.cc tokens_command.cc
       trust_commands.cc trust_io.cc completion_command.cc
  DEPS platform dds trust sim audit adversary robot sync mission metrics world merkle crypto util view
  EXTERNAL CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
# Where the default missions are: installed beside the program, else this
# source tree's (a build that was never installed).
include(GNUInstallDirs)
file(RELATIVE_PATH swarmctl_data_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/swarmproof/missions)
target_compile_definitions(swarmctl PRIVATE SWARMPROOF_INSTALLED_MISSIONS="${swarmctl_data_from_bin}"
                                            SWARMPROOF_SOURCE_MISSIONS="${SWARMPROOF_SOURCE_ROOT}/missions")
