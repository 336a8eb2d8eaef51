# The DDS layer: the wire types idlc generates from idl/swarmproof.idl, RAII
# wrappers over Cyclone DDS's C API (entities.h), the topics, partitions and
# QoS of every wire type (topics.h), and the codec between wire samples and
# the core's messages, and the sealed codec that seals and opens every sample
# (the trust boundary, sealed_codec.h). Everything here pins DDS to loopback unless the caller
# configures another interface (config.h).
find_package(CycloneDDS 0.10 REQUIRED)

idlc_generate(TARGET swarmproof_idl FILES ${SWARMPROOF_SOURCE_ROOT}/idl/swarmproof.idl)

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

swarmproof_component(NAME dds KIND STATIC
  SRCS config.cc entities.cc codec.cc sealed_codec.cc topics.cc chunk_reply_writers.cc trust_link.cc
  DEPS receipt trust robot sync mission crypto util
  EXTERNAL swarmproof_wire CycloneDDS::ddsc)
