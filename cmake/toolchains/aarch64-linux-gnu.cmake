# Cross-compiling for 64-bit ARM (arm64: Raspberry Pi 3/4/5, Jetson, most
# current robot computers) with Debian's toolchain. Use:
#   tools/cross-build.sh arm64
# or by hand:
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SWARMPROOF_CROSS_TRIPLET aarch64-linux-gnu)
set(SWARMPROOF_DEB_ARCH arm64)
set(SWARMPROOF_QEMU_NAME qemu-aarch64-static)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
