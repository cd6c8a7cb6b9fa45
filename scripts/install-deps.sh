#!/usr/bin/env bash
# Installs every Debian package graspbench needs to build, test and run.
# Idempotent: when everything is present it only runs dpkg queries (well under a second).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libbullet-dev libbullet-extras-dev
  libeigen3-dev
  libopencv-dev
  libassimp-dev
  libosmesa6-dev libgl-dev
  libtorch-dev
  libopenblas0-pthread
  liburdfdom-dev
  libtinyxml-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  # tests/slurm: a single-node Slurm cluster on localhost (docs/scaling.md); jq compares its records
  slurmctld slurmd slurm-client munge jq
  # make fuzz and make test-sanitize (docs/hardening.md)
  clang libclang-rt-14-dev
  # scripts/check-format.sh (ctest format.check): the layout in .clang-format
  clang-format
  # compiler cache for the three builds of `.ci/run` (its folder outside the clone, docs/hardening.md)
  ccache
  # the example external detector tools/detectors/depth_peak_detector.py and its test (docs/bring-your-own.md)
  python3 python3-numpy python3-opencv
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
