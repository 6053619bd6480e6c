#!/usr/bin/env bash
# Installs the Debian 12 packages snell needs that this machine lacks (apt-get, as root or with
# sudo). Safe to run again: it installs nothing when everything is there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libgmp-dev libmpfr-dev libtbb-dev libeigen3-dev     # core: exact fallbacks, threads, Eigen
  libcgal-dev libopenmesh-dev                         # geometry
  libceres-dev                                        # design
  libvtk9-dev xvfb xauth                              # viz (VTK renders under xvfb-run)
  libembree-dev libbenchmark-dev libgtest-dev libgmock-dev   # baselines, benchmarks, tests
  nlohmann-json3-dev                                  # JSON lines and scene files
  clang libclang-rt-14-dev                            # libFuzzer targets (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup-debian: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
