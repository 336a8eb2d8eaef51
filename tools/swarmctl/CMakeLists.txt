# swarmctl, the operator's CLI: missions and trees, keys, pushing and
# watching a swarm, running one (swarmd and sim-bridge processes), the
# in-process experiments and attacks, the audit, Table 1.
swarmproof_component(NAME swarmctl KIND EXECUTABLE
  SRCS main.cc mission_io.cc mission_commands.cc bench_table1.cc key_commands.cc swarm_commands.cc push_command.cc
       status_command.cc inject_command.cc run_command.cc run_launch.cc run_loop.cc run_report.cc run_picture.cc
       experiment_command.cc attack_command.cc update_experiment_command.cc audit_command.cc tokens_command.cc
       trust_commands.cc trust_io.cc completion_command.cc view_command.cc view_server.cc live_view.cc
       receipt_commands.cc tree_server.cc
  DEPS platform dds receipt trust sim audit adversary robot sync mission metrics world merkle crypto util view
  EXTERNAL CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::HTTPLIB)
# The view's page (view_page/), built in as bytes: served from memory, with
# no file beside the program and nothing from the network.
set(view_page_files ${CMAKE_CURRENT_SOURCE_DIR}/view_page/index.html ${CMAKE_CURRENT_SOURCE_DIR}/view_page/view.js
                    ${CMAKE_CURRENT_SOURCE_DIR}/view_page/view.css)
set(view_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc)
list(JOIN view_page_files "|" view_page_list)  # one argument: a ';' would split it
add_custom_command(OUTPUT ${view_assets_cc}
                   COMMAND ${CMAKE_COMMAND} -DOUT=${view_assets_cc} -DFILES=${view_page_list}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/embed-assets.cmake
                   VERBATIM
                   DEPENDS ${view_page_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed-assets.cmake
                   COMMENT "Embedding the view's page")
target_sources(swarmctl PRIVATE ${view_assets_cc})
# Where the default missions are: installed beside the program, else this
# source tree's (a build that was never installed).
include(GNUInstallDirs)
file(RELATIVE_PATH swarmctl_data_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/swarmproof/missions)
target_compile_definitions(swarmctl PRIVATE SWARMPROOF_INSTALLED_MISSIONS="${swarmctl_data_from_bin}"
                                            SWARMPROOF_SOURCE_MISSIONS="${SWARMPROOF_SOURCE_ROOT}/missions")
