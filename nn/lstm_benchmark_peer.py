#!/usr/bin/env python3
"""PyTorch peer of nn/lstm_benchmark.cc (BM_LstmEncoderForwardBackward): torch.nn.LSTM(32, 32)
over batch 240 x 25 tokens x 32 features, forward to the final h, sum, backward into the
weights and the input (no optimizer). Run it as the shared peer.sh runs its scripts (same
environment):

  unset OPENBLAS_CORETYPE OPENBLAS_L2_SIZE
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-openmp MALLOC_MMAP_THRESHOLD_=1073741824 \
  MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=268435456 \
  taskset -c 1 /usr/bin/python3 nn/lstm_benchmark_peer.py --threads 1

Prints one JSON line; "ups" is forward+backward passes per second (wall) and "ups_cpu" per
CPU-second of this process.
"""
import argparse
import json
import os
import time

import torch
import torch.nn as nn


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--batch", type=int, default=240)
    p.add_argument("--tokens", type=int, default=25)
    p.add_argument("--width", type=int, default=32)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=5.0)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    lstm = nn.LSTM(a.width, a.width, batch_first=True)
    x = torch.randn(a.batch, a.tokens, a.width, requires_grad=True)

    def step():
        _, (h, _) = lstm(x)
        lstm.zero_grad(set_to_none=True)
        x.grad = None
        h[-1].sum().backward()

    for _ in range(20):
        step()
    n, t0, c0 = 0, time.perf_counter(), os.times()
    while time.perf_counter() - t0 < a.seconds:
        step()
        n += 1
    dt, c1 = time.perf_counter() - t0, os.times()
    cpu = (c1.user + c1.system) - (c0.user + c0.system)
    print(json.dumps({"impl": "pytorch", "mode": "lstm_encoder_fwd_bwd", "batch": a.batch,
                      "tokens": a.tokens, "width": a.width, "threads": a.threads,
                      "iterations": n, "seconds": round(dt, 3), "ups": round(n / dt, 2),
                      "ups_cpu": round(n / cpu, 2), "torch": torch.__version__}))


if __name__ == "__main__":
    main()
