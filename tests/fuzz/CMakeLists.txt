# The libFuzzer harnesses, a project of their own: the fuzz build compiles
# only the sources the harnesses reach, every one of them under clang's
# AddressSanitizer and UndefinedBehaviorSanitizer with libFuzzer's coverage.
# tools/fuzz.sh configures, builds and runs it (docs/fuzzing.md).
cmake_minimum_required(VERSION 3.25)
project(swarmproof_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer); tools/fuzz.sh uses clang-14")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
get_filename_component(SWARMPROOF_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# -O1 as libFuzzer recommends; no -DNDEBUG, so asserts stay on. Everything is
# instrumented (fuzzer-no-link); only the harness executables link libFuzzer.
# SWARMPROOF_FUZZ_COVERAGE builds the same harnesses for llvm-cov instead
# (source-based coverage, no sanitizers), to measure what a corpus reaches
# (tools/fuzz.sh --coverage).
option(SWARMPROOF_FUZZ_COVERAGE "Build for coverage reports instead of fuzzing" OFF)
if(SWARMPROOF_FUZZ_COVERAGE)
  set(SANITIZERS -fprofile-instr-generate -fcoverage-mapping)
  add_compile_options(-O0 -g ${SANITIZERS})
else()
  set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
  # Line tables are all a sanitizer report needs, and cost far less to build than -g.
  add_compile_options(-O1 -gline-tables-only -fno-omit-frame-pointer ${SANITIZERS} -fsanitize=fuzzer-no-link)
endif()
add_link_options(${SANITIZERS})

find_package(OpenSSL 3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The project's own component targets, under the sanitizers: only those the
# harnesses link are built (EXCLUDE_FROM_ALL), from the same declarations as
# the main build, so this build never lists lib's sources again.
set(SWARMPROOF_SOURCE_ROOT ${SWARMPROOF_SOURCE_DIR})
include(${SWARMPROOF_SOURCE_ROOT}/cmake/swarmproof.cmake)
add_subdirectory(${SWARMPROOF_SOURCE_ROOT}/lib lib EXCLUDE_FROM_ALL)
add_subdirectory(${SWARMPROOF_SOURCE_ROOT}/platform platform EXCLUDE_FROM_ALL)
add_subdirectory(${SWARMPROOF_SOURCE_ROOT}/sim-bridge sim-bridge EXCLUDE_FROM_ALL)

# What the harnesses reach: the hashing, tree, proof, mission, tree-file,
# proof-JSON, state-file and announcement code of the core, the DDS codec
# with the generated wire types, and the tracker lines.
add_library(fuzz_code STATIC wire_sample.cc)
target_include_directories(fuzz_code PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_code PUBLIC swarmproof_mission swarmproof_sync swarmproof_receipt swarmproof_dds swarmproof_bridge)

set(SWARMPROOF_FUZZ_TARGETS
  inclusion_proof chunk_proof proof_json tree_file state_file announcement_file mission tracker_line codec_sample
  codec_cdr sealed_sample)
foreach(target IN LISTS SWARMPROOF_FUZZ_TARGETS)
  add_executable(${target}_fuzz ${target}_fuzz.cc)
  target_compile_options(${target}_fuzz PRIVATE -Wall -Wextra -Wshadow)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target}_fuzz PRIVATE fuzz_code)
endforeach()

# Writes the generated seed corpora (tools/fuzz.sh --make-seeds); not part of
# the default build, which tools/test.sh times.
add_executable(make_seeds EXCLUDE_FROM_ALL make_seeds.cc)
target_link_libraries(make_seeds PRIVATE fuzz_code)
