#!/usr/bin/env bash
# Installs the Debian 12 packages swarmproof builds and runs with. Idempotent:
# does nothing when every package is already installed.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  cyclonedds-dev cyclonedds-tools   # DDS (C API) and idlc
  libssl-dev                        # SHA-2, SHA-3, Ed25519
  libeigen3-dev                     # geometry of the kinematic world
  libspdlog-dev                     # logs
  libgtest-dev libgmock-dev         # unit tests
  libbenchmark-dev                  # the benchmark binary
  libcli11-dev                      # command lines
  nlohmann-json3-dev                # mission, proof and record files
  python3                           # test helpers and plots
  python3-matplotlib                # tools/plot-figures.py (with /usr/bin/python3)
  python3-scipy                     # tools/agreement.py's statistics (with /usr/bin/python3)
  jq                                # the DDS round-trip benchmark script
  iproute2 nftables                 # the lossy-LAN test: namespaces, packet loss
  tcpdump                           # the eavesdropping test: every packet of a run
  clang-14 libclang-rt-14-dev llvm-14   # tools/fuzz.sh: libFuzzer, ASan/UBSan, llvm-symbolizer
  libcpp-httplib-dev                # swarmctl view: the local web server
  help2man                          # the package's man pages, made from --help at build time
  dpkg-dev                          # cpack's .deb (dpkg-shlibdeps) and package_test
  systemd                           # package_test: systemd-analyze verify on the units
  chromium chromium-driver python3-selenium   # the live view's browser test (headless)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
