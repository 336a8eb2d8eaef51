# The platform layer: what the shells (daemon/, sim-bridge/, tools/) share of
# the operating system, below them and above lib/: files, processes, keys and
# credential directories on disk, and (dds/) Cyclone DDS.
swarmproof_component(NAME platform KIND STATIC
  SRCS file_io.cc file_system.cc keys.cc process.cc credentials.cc
  DEPS trust crypto util)
add_subdirectory(dds)
