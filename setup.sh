#!/usr/bin/env bash
# Installs every Debian 12 package ctxrl needs to build, test and plot (idempotent; run as root).
set -euo pipefail
packages=(
  bazel-bootstrap bazel-rules-java bazel-rules-proto  # Bazel 4.2, offline rule sets
  g++ python3                                         # toolchain; Bazel's py rules
  clang libclang-rt-14-dev                            # fuzz targets: libFuzzer, ASan, UBSan
  libeigen3-dev libopenblas-dev libopenblas-pthread-dev  # tensor core: Eigen + OpenBLAS GEMM
  libabsl-dev libprotobuf-dev protobuf-compiler       # status, flags, strings; configs, results
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libmujoco-dev                                       # MuJoCo 2.2 physics
  python3-matplotlib python3-numpy                    # report figures
  slurmctld slurmd slurm-client munge procps          # the Slurm backend's test cluster; pgrep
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

# The default build targets x86-64 CPUs with AVX-512 (x86-64-v4), which gives the same numbers
# on every such CPU. On one without it, select the AVX2 build (.bazelrc), whose numbers differ.
user_rc="$(dirname "$0")/user.bazelrc"
for flag in avx512f avx512bw avx512cd avx512dq avx512vl; do
  if ! grep -qw "$flag" /proc/cpuinfo; then
    grep -qs -- "--config=avx2" "$user_rc" ||
      echo "build --config=avx2  # setup.sh: this CPU lacks $flag" >>"$user_rc"
    consumer_rc="$(dirname "$0")/examples/autodiff_consumer/user.bazelrc"
    grep -qs -- "x86-64-v3" "$consumer_rc" ||
      echo "build --copt=-march=x86-64-v3 --host_copt=-march=x86-64-v3  # setup.sh: no $flag" \
        >>"$consumer_rc"
    echo "setup.sh: this CPU lacks $flag; building for AVX2 (results differ from AVX-512 machines)"
    break
  fi
done
