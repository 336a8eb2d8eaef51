# The platform layer: what the shells (daemon/, sim-bridge/, tools/) share of
# the operating system, below them and above lib/: files, processes, keys and
# credential directories on disk, and (dds/) Cyclone DDS.
swarmproof_component(NAME platform KIND STATIC
  SRCS command_line.cc file_io.cc file_system.cc keys.cc output_file.cc process.cc credentials.cc world_profile_file.cc
  DEPS profile trust crypto util
  EXTERNAL CLI11::CLI11)
# --version says the project's version.
set_source_files_properties(command_line.cc PROPERTIES COMPILE_DEFINITIONS SWARMPROOF_VERSION="${PROJECT_VERSION}")
add_subdirectory(dds)
