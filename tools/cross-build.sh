#!/usr/bin/env bash
# Cross-builds swarmd, sim-bridge and swarmctl for an ARM robot computer with
# Debian's cross toolchain, into build-ARCH/ (README.md, "On ARM").
#
#   tools/cross-build.sh arm64|armhf            # install what is missing, build
#   tools/cross-build.sh arm64 --package        # ... and the .deb (cpack)
#   tools/cross-build.sh arm64 --test           # ... and the cross-architecture test
#
# Installs, once: the foreign architecture (dpkg --add-architecture), the
# cross compiler (crossbuild-essential-ARCH), the target's libraries as
# multiarch -dev packages (libssl-dev:ARCH ...; header-only libraries and
# idlc are the host's) and qemu-user-static, which runs the target's
# programs here (man pages at build time, the test). Needs root (or sudo)
# for that; the build itself does not.
#
# --test runs tests/cross/cross_arch_test.py: an ARCH swarmd under qemu and
# a native swarmd sync a mission over DDS on loopback, and each reads the
# other's state files. It needs the native build too (build/, or
# SWARMPROOF_NATIVE_BUILD), which it builds if missing. The cross build takes
# minutes on 2 cores, so it is not in the default ctest suite.
#
# Environment: JOBS (default 2), NICE (default 10), SWARMPROOF_NATIVE_BUILD.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
arch=${1:-}
shift || true
case "$arch" in
  arm64) triplet=aarch64-linux-gnu ;;
  armhf) triplet=arm-linux-gnueabihf ;;
  *) echo "usage: tools/cross-build.sh arm64|armhf [--package] [--test]" >&2; exit 2 ;;
esac
package=0
test=0
for a in "$@"; do
  case "$a" in
    --package) package=1 ;;
    --test) test=1 ;;
    *) echo "cross-build: unknown option $a" >&2; exit 2 ;;
  esac
done
jobs=${JOBS:-2}
nice=${NICE:-10}

# ---- What the build needs of the target architecture. The -dev packages
# with libraries must be of ARCH (":$arch"); the header-only ones are
# architecture-independent and shared with the host build.
packages=(
  "crossbuild-essential-$arch"
  qemu-user-static                       # the target's programs, run here
  cyclonedds-tools                       # idlc, the host's
  help2man                               # man pages (run under qemu)
  "cyclonedds-dev:$arch" "libssl-dev:$arch" "libspdlog-dev:$arch" "libfmt-dev:$arch"
  "libcpp-httplib-dev:$arch"
  libeigen3-dev nlohmann-json3-dev libcli11-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "cross-build: need root (or sudo) to install ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  echo "cross-build: installing ${missing[*]}" >&2
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    $sudo dpkg --add-architecture "$arch"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # A multiarch package installs beside the host's only at the host's exact
  # version: apt may upgrade the host's copy (libc6, libssl3) to match.
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ---- The build: the three programs and what the package needs; no tests or
# benchmarks (they would need GoogleTest of ARCH and minutes more).
build="$here/build-$arch"
nice -n "$nice" cmake -S "$here" -B "$build" \
  -DCMAKE_TOOLCHAIN_FILE="$here/cmake/toolchains/$triplet.cmake" \
  -DSWARMPROOF_WERROR=ON -DSWARMPROOF_BUILD_TESTS=OFF -DSWARMPROOF_BUILD_BENCH=OFF \
  $(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache) >/dev/null
nice -n "$nice" cmake --build "$build" -j "$jobs" --target swarmd sim-bridge swarmctl package-files
for p in swarmd sim-bridge swarmctl; do
  file "$build/bin/$p" 2>/dev/null | sed "s|$here/||" || true
done

if [ "$package" -eq 1 ]; then
  (cd "$build" && nice -n "$nice" cpack -G DEB)
fi

if [ "$test" -eq 1 ]; then
  native=${SWARMPROOF_NATIVE_BUILD:-$here/build}
  if [ ! -x "$native/bin/swarmd" ] || [ ! -x "$native/bin/swarmctl" ]; then
    [ -f "$native/CMakeCache.txt" ] || cmake -S "$here" -B "$native" -DSWARMPROOF_WERROR=ON >/dev/null
    nice -n "$nice" cmake --build "$native" -j "$jobs" --target swarmd swarmctl
  fi
  /usr/bin/python3 "$here/tests/cross/cross_arch_test.py" --native "$native/bin" --cross "$build/bin" \
    --qemu "$(command -v "qemu-${triplet%%-*}-static")" \
    --sysroot / --missions "$here/missions" --domain "${SWARMPROOF_CROSS_DOMAIN:-228}"
fi
