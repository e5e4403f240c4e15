#!/usr/bin/env bash
# Installs every Debian 12 package ctxrl needs to build, test and plot (idempotent; run as root).
set -euo pipefail
packages=(
  bazel-bootstrap bazel-rules-java bazel-rules-proto  # Bazel 4.2, offline rule sets
  g++ python3                                         # toolchain; Bazel's py rules
  libeigen3-dev libopenblas-dev libopenblas-pthread-dev  # tensor core: Eigen + OpenBLAS GEMM
  libabsl-dev libprotobuf-dev protobuf-compiler       # status, flags, strings; configs, results
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libmujoco-dev                                       # MuJoCo 2.2 physics
  python3-matplotlib python3-numpy                    # report figures
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
