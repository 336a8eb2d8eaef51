#!/usr/bin/env bash
# Rehearses docs/deploy.md (tests/deploy/deploy_rehearsal_test.py): three
# network namespaces as the operator laptop, the tracker PC and a robot
# computer, the package installed on each, the guide's commands run as
# written. Needs root; about a minute, so not in the default ctest suite.
#
#   tools/deploy-rehearsal.sh [BUILD_DIR] [DOMAIN]     # defaults: build, 229
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
domain=${2:-229}
[ -f "$build/CMakeCache.txt" ] || cmake -S "$here" -B "$build" -DSWARMPROOF_WERROR=ON >/dev/null
nice -n "${NICE:-5}" cmake --build "$build" -j "${JOBS:-2}" --target swarmd sim-bridge swarmctl package-files
exec /usr/bin/python3 "$here/tests/deploy/deploy_rehearsal_test.py" "$(cd "$build" && pwd)" "$here" "$domain"
