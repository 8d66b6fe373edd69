#!/usr/bin/env bash
# Installs every Debian 12 package dart needs to build, test and run.
# Idempotent and quiet: packages already present are skipped; a failure names the step.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git cpp
  # middleware
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools  # unitree_sdk2's DDS: the wire test (tests/integration/wire)
  # physics, robot description, vision
  libmujoco-dev libqhull-dev liburdfdom-dev liburdfdom-headers-dev libopencv-dev libeigen3-dev
  # learning: libtorch on OpenBLAS (the reference BLAS is ~13x slower)
  libtorch-dev libopenblas0-pthread libopenblas-dev
  # the policy's ONNX export (protobuf types, checker) and its check in numpy (tests/unit/policy_export)
  libonnx-dev libprotobuf-dev python3-onnx
  # everything else
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev libsqlite3-dev sqlite3 libzip-dev zlib1g-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy  # np.load/np.savez cross-checks of the clip npz (tests/unit/motion)
  iproute2       # ip netns: the multi-host tests (tests/integration/multihost)
)

log() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

[ -r /etc/debian_version ] || die "this script expects Debian 12 (no /etc/debian_version)"
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || die "run as root or install sudo"
  SUDO=sudo
else
  SUDO=
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  log "all ${#PACKAGES[@]} packages present"
else
  log "installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq >/tmp/dart-setup-apt.log 2>&1 ||
    die "apt-get update failed (see /tmp/dart-setup-apt.log)"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >>/tmp/dart-setup-apt.log 2>&1 ||
    die "apt-get install failed for: ${missing[*]} (see /tmp/dart-setup-apt.log)"
fi

# Prefer the threaded OpenBLAS for libblas.so.3 (libtorch links the generic name).
for alt in libblas.so.3 liblapack.so.3; do
  path=$(update-alternatives --list "${alt}-x86_64-linux-gnu" 2>/dev/null | grep openblas-pthread | head -n1 || true)
  if [ -n "$path" ]; then
    $SUDO update-alternatives --set "${alt}-x86_64-linux-gnu" "$path" >/dev/null 2>&1 || true
  fi
done

command -v fastddsgen >/dev/null || die "fastddsgen not on PATH after install"
log "ready"
