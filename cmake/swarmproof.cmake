# The project's components and the rules between them.
#
# Every library and program is declared with swarmproof_component(), which
# names the components it depends on. The declaration is the contract: at the
# end of configuration tools/check-layering.py reads every declaration and
# every `#include "..."` in each component's folder, and configuration fails
# when
#   - a file includes a header of a component its own does not depend on
#     (directly or through its dependencies),
#   - the declared dependencies form a cycle,
#   - a dependency points the wrong way between top-level folders: lib/ on
#     lib/ only; platform/ on lib/ and platform/; daemon/, sim-bridge/ and
#     tools/ on lib/ and platform/ (and their own folder), never on each other,
#   - production code depends on a TESTONLY component, or lib/ includes a
#     header of I/O, clocks or DDS.
# So a wrong arrow is refused by the build, not found in review.
#
# swarmproof_component(NAME <name>
#   KIND STATIC | INTERFACE | EXECUTABLE
#   [SRCS <file>...]          sources, relative to the current folder
#   [DEPS <component>...]     components of this project it may use
#   [EXTERNAL <target>...]    imported targets (OpenSSL::Crypto, ...)
#   [TESTONLY])               only tests and test programs may depend on it
#
# A library's target is swarmproof_<name>; an executable's is <name>. A
# component owns its sources and the other files of its folder
# (CMAKE_CURRENT_SOURCE_DIR), except those of a sub-folder that another
# component owns. Where several components share a folder (two benchmark
# programs), each owns its sources and they share its headers.
include_guard(GLOBAL)

set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENTS "")

function(swarmproof_component)
  cmake_parse_arguments(C "TESTONLY" "NAME;KIND" "SRCS;DEPS;EXTERNAL" ${ARGN})
  if(NOT C_NAME OR NOT C_KIND)
    message(FATAL_ERROR "swarmproof_component: NAME and KIND are required")
  endif()
  if(C_KIND STREQUAL "EXECUTABLE")
    set(target ${C_NAME})
    add_executable(${target} ${C_SRCS})
    set(scope PRIVATE)
  elseif(C_KIND STREQUAL "INTERFACE")
    set(target swarmproof_${C_NAME})
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  elseif(C_KIND STREQUAL "STATIC")
    set(target swarmproof_${C_NAME})
    add_library(${target} STATIC ${C_SRCS})
    set(scope PUBLIC)
  else()
    message(FATAL_ERROR "swarmproof_component(${C_NAME}): KIND must be STATIC, INTERFACE or EXECUTABLE")
  endif()
  # Every header is included from the source root ("lib/..." is the one
  # exception: lib/ is also an include root, for "crypto/hasher.h").
  target_include_directories(${target} ${scope} ${SWARMPROOF_SOURCE_ROOT} ${SWARMPROOF_SOURCE_ROOT}/lib)
  foreach(dep IN LISTS C_DEPS)
    target_link_libraries(${target} ${scope} swarmproof_${dep})
  endforeach()
  if(C_EXTERNAL)
    target_link_libraries(${target} ${scope} ${C_EXTERNAL})
  endif()
  file(RELATIVE_PATH folder ${SWARMPROOF_SOURCE_ROOT} ${CMAKE_CURRENT_SOURCE_DIR})
  set_property(GLOBAL APPEND PROPERTY SWARMPROOF_COMPONENTS ${C_NAME})
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_FOLDER ${folder})
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_KIND ${C_KIND})
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_DEPS "${C_DEPS}")
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_EXTERNAL "${C_EXTERNAL}")
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_TESTONLY ${C_TESTONLY})
  set(srcs "")
  foreach(src IN LISTS C_SRCS)
    get_filename_component(abs ${src} ABSOLUTE)
    file(RELATIVE_PATH rel ${SWARMPROOF_SOURCE_ROOT} ${abs})
    list(APPEND srcs ${rel})
  endforeach()
  set_property(GLOBAL PROPERTY SWARMPROOF_COMPONENT_${C_NAME}_SRCS "${srcs}")
endfunction()

# Writes the declarations to <build>/components.json and checks them (see the
# top of this file). Called once, after every component is declared.
function(swarmproof_check_layering)
  get_property(components GLOBAL PROPERTY SWARMPROOF_COMPONENTS)
  set(entries "")
  foreach(c IN LISTS components)
    get_property(folder GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_FOLDER)
    get_property(kind GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_KIND)
    get_property(deps GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_DEPS)
    get_property(external GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_EXTERNAL)
    get_property(testonly GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_TESTONLY)
    get_property(srcs GLOBAL PROPERTY SWARMPROOF_COMPONENT_${c}_SRCS)
    set(src_list "")
    foreach(f IN LISTS srcs)
      list(APPEND src_list "\"${f}\"")
    endforeach()
    list(JOIN src_list ", " src_json)
    set(dep_list "")
    foreach(d IN LISTS deps)
      list(APPEND dep_list "\"${d}\"")
    endforeach()
    list(JOIN dep_list ", " dep_json)
    set(ext_list "")
    foreach(e IN LISTS external)
      list(APPEND ext_list "\"${e}\"")
    endforeach()
    list(JOIN ext_list ", " ext_json)
    if(testonly)
      set(testonly_json true)
    else()
      set(testonly_json false)
    endif()
    list(APPEND entries
         "  {\"name\": \"${c}\", \"folder\": \"${folder}\", \"kind\": \"${kind}\", \"deps\": [${dep_json}], \"external\": [${ext_json}], \"testonly\": ${testonly_json}, \"srcs\": [${src_json}]}")
  endforeach()
  list(JOIN entries ",\n" body)
  set(manifest ${PROJECT_BINARY_DIR}/components.json)
  file(WRITE ${manifest} "[\n${body}\n]\n")
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} ${SWARMPROOF_SOURCE_ROOT}/tools/check-layering.py ${manifest} ${SWARMPROOF_SOURCE_ROOT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the layering check refused this tree:\n${out}${err}")
  endif()
endfunction()
