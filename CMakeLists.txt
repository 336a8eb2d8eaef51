# swarmproof: a swarm of robots carries out a mission none of them can read.
# lib/ is the pure core; daemon/, sim-bridge/ and tools/ are thin shells around it.
cmake_minimum_required(VERSION 3.25)
# C is needed as well as C++: idlc generates C sources for the DDS types.
project(swarmproof VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program in one place: build/bin/swarmctl, build/bin/swarmd, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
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

add_subdirectory(lib)
add_subdirectory(daemon)
add_subdirectory(sim-bridge)
add_subdirectory(tools)

if(SWARMPROOF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
