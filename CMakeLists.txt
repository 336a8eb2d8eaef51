# swarmproof: a swarm of robots carries out a mission none of them can read.
# lib/ is the pure core; platform/ holds what the shells share of the OS and
# DDS; daemon/, sim-bridge/ and tools/ are thin shells around the core.
# docs/architecture.md draws the components and what each may use.
cmake_minimum_required(VERSION 3.25)
# -O2, not CMake's -O3, for Release: set before project() so that it is the
# cached default (see the build type below).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags (C)")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags (C++)")
# C is needed as well as C++: idlc generates C sources for the DDS types.
project(swarmproof VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program in one place: build/bin/swarmctl, build/bin/swarmd, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# One default build: -O2 without debug info (-g nearly doubles the compile
# time of the JSON- and CLI-heavy files, and the suite must build and run
# inside CI's time on 2 cores). SWARMPROOF_ASSERTS keeps assert() on in it:
# tools/test.sh builds the core's unit tests that way too. For a debugger,
# configure with -DCMAKE_BUILD_TYPE=RelWithDebInfo or Debug.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release: -O2, no debug info)" FORCE)
endif()
option(SWARMPROOF_ASSERTS "Keep assert() checks on whatever the build type" OFF)
if(SWARMPROOF_ASSERTS)
  add_compile_options(-UNDEBUG)
endif()

option(SWARMPROOF_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SWARMPROOF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SWARMPROOF_BUILD_BENCH "Build the Google Benchmark binary" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(SWARMPROOF_WERROR)
  add_compile_options(-Werror)
endif()

find_package(OpenSSL 3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # swarmctl view's web server

set(SWARMPROOF_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(cmake/swarmproof.cmake)

add_subdirectory(lib)
add_subdirectory(platform)
add_subdirectory(daemon)
add_subdirectory(sim-bridge)
add_subdirectory(tools)

# `cmake --install`: the three programs, and the paper's missions where
# swarmctl looks for its defaults (tools/swarmctl/mission_io.h).
include(GNUInstallDirs)
install(TARGETS swarmctl swarmd sim-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY missions/ DESTINATION ${CMAKE_INSTALL_DATADIR}/swarmproof/missions FILES_MATCHING PATTERN "*.json")
# Installing (and cpack) takes what is built: the package needs the three
# programs, not the test suite.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
# The rest of the Debian package: units, man pages, completion (cpack).
include(cmake/packaging.cmake)

if(SWARMPROOF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

swarmproof_check_layering()
