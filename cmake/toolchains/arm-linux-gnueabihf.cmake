# Cross-compiling for 32-bit ARM with hardware floating point (armhf:
# ARMv7 boards such as the paper's Gumstix Overo, older Raspberry Pis) with
# Debian's toolchain. Use:
#   tools/cross-build.sh armhf
set(CMAKE_SYSTEM_PROCESSOR arm)
set(SWARMPROOF_CROSS_TRIPLET arm-linux-gnueabihf)
set(SWARMPROOF_DEB_ARCH armhf)
set(SWARMPROOF_QEMU_NAME qemu-arm-static)
# gcc notes on every std::span<uint64_t> and std::map argument that their
# passing changed in GCC 7.1: true, and of no matter when everything is
# built by one compiler.
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
