#!/usr/bin/env bash
# Runs one of the repository's PyTorch peers (the *_peer.py beside a benchmark) with Debian's
# PyTorch, OpenBLAS choosing its own (AVX-512) kernels and glibc malloc kept off mmap, for this
# benchmark process only (never in tests or CI). Paths are relative to the repository root:
#   bench/run_peer.sh [--same-blas-kernels] nn/lstm_benchmark_peer.py [--threads 1 --seconds 5]
# --same-blas-kernels keeps this machine's OPENBLAS_CORETYPE (AVX2 kernels, as ctxrl's tests and
# runs use) so that both sides run the same GEMM kernels. Installs python3-torch on first use
# (as root).
set -euo pipefail
same_kernels=0
if [ "${1:-}" = "--same-blas-kernels" ]; then same_kernels=1; shift; fi
script=${1:?usage: bench/run_peer.sh [--same-blas-kernels] PKG/NAME_peer.py [options]}; shift
root=$(cd "$(dirname "$0")/.." && pwd)
py=/usr/bin/python3
lib=/usr/lib/x86_64-linux-gnu
if ! "$py" -c 'import torch' 2>/dev/null || [ ! -d "$lib/openblas-openmp" ]; then
  apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q python3-torch libopenblas0-openmp >/dev/null
fi
[ "$same_kernels" -eq 1 ] || unset OPENBLAS_CORETYPE OPENBLAS_L2_SIZE
export LD_LIBRARY_PATH=$lib/openblas-openmp PYTHONPATH=$root/bench \
  MALLOC_MMAP_THRESHOLD_=1073741824 MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=268435456
exec "$py" "$root/$script" "$@"
