# swarmd's DDS layer: the wire types idlc generates from idl/swarmproof.idl,
# RAII wrappers over Cyclone DDS's C API, and the codec between wire samples
# and the core's messages. Everything here pins DDS to loopback unless the
# caller configures another interface (daemon/dds/config.h).
find_package(CycloneDDS 0.10 REQUIRED)

idlc_generate(TARGET swarmproof_idl FILES ${CMAKE_SOURCE_DIR}/idl/swarmproof.idl)

# idlc_generate's target is an INTERFACE library carrying the generated .c:
# linking it from several targets would compile (and define) the descriptors
# once per target. Compile its sources exactly once, here, and have everything
# link swarmproof_wire instead.
get_target_property(swarmproof_idl_sources swarmproof_idl INTERFACE_SOURCES)
add_library(swarmproof_wire STATIC ${swarmproof_idl_sources})
add_dependencies(swarmproof_wire swarmproof_idl_generate)
# SYSTEM: the generated header is not ours to keep warning-clean under -Werror.
target_include_directories(swarmproof_wire SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(swarmproof_wire PUBLIC CycloneDDS::ddsc)
# The project's warning list includes a C++-only flag that gcc reports as
# noise on every C file; this library is C only.
get_target_property(swarmproof_wire_options swarmproof_wire COMPILE_OPTIONS)
if(swarmproof_wire_options)
  list(REMOVE_ITEM swarmproof_wire_options -Wnon-virtual-dtor)
  set_property(TARGET swarmproof_wire PROPERTY COMPILE_OPTIONS ${swarmproof_wire_options})
endif()

add_library(swarmproof_dds STATIC
  dds/config.cc
  dds/dds.cc
  dds/codec.cc
  dds/topics.cc
)
# Headers are included as "daemon/dds/...": a daemon/ include root would make
# "dds/dds.h" shadow Cyclone's <dds/dds.h>.
target_include_directories(swarmproof_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(swarmproof_dds PUBLIC swarmproof_wire swarmproof_core CycloneDDS::ddsc)

# swarmd: the daemon itself.
add_executable(swarmd
  swarmd/main.cc
  swarmd/daemon.cc
  swarmd/state_store.cc
  swarmd/malformed_samples.cc
)
# -iquote, not -I: with daemon/ on the <...> search path, Cyclone's
# <dds/dds.h> resolves to daemon/dds/dds.h and nothing compiles.
target_compile_options(swarmd PRIVATE "SHELL:-iquote ${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(swarmd PRIVATE swarmproof_dds swarmproof_shell spdlog::spdlog CLI11::CLI11)
