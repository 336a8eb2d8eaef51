# What the Debian cross toolchain files share (included by
# aarch64-linux-gnu.cmake and arm-linux-gnueabihf.cmake, which set
# SWARMPROOF_CROSS_TRIPLET and SWARMPROOF_DEB_ARCH first).
#
# Debian's way: the cross compiler from crossbuild-essential-ARCH, and the
# target's libraries as multiarch -dev packages (`dpkg --add-architecture
# ARCH`, `apt-get install libssl-dev:ARCH ...`), which install beside the
# host's in /usr/lib/TRIPLET and /usr/include/TRIPLET. The headers that are
# not architecture-specific (/usr/include, header-only libraries such as
# CLI11, nlohmann-json, Eigen) are shared with the host. Host tools (idlc)
# come from the host's PATH. tools/cross-build.sh installs all of it.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${SWARMPROOF_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${SWARMPROOF_CROSS_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${SWARMPROOF_CROSS_TRIPLET})

# Libraries and packages' CMake files from the target's multiarch folders
# only; programs (idlc) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config: the target's .pc files, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${SWARMPROOF_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# Running the target's programs at build time (man pages, completion) and in
# tests: qemu-user with -L /, so that the loader and libc are the multiarch
# ones (libc6:ARCH, the host's exact version), which the -dev packages'
# libraries were built against. With -L /usr/TRIPLET (the cross
# toolchain's own libc) programs hang at their first thread.
find_program(SWARMPROOF_QEMU ${SWARMPROOF_QEMU_NAME})
if(SWARMPROOF_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${SWARMPROOF_QEMU} -L /)
endif()
