#!/usr/bin/env python3
"""PyTorch peer of nn/hypernetwork_benchmark.cc (BM_HyperAdapterForwardBackward): batch 240,
z 8 -> 64 -> 64 -> 16 672 generated adapter weights (W1 32x256, b1, W2 256x32, b2) applied to a
256-wide h as h <- relu(h + A(h)) with torch.bmm, forward and backward into the hypernetwork,
z and h. Run it as the shared peer.sh runs its scripts (same environment):

  unset OPENBLAS_CORETYPE OPENBLAS_L2_SIZE
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-openmp MALLOC_MMAP_THRESHOLD_=1073741824 \
  MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=268435456 \
  taskset -c 1 /usr/bin/python3 nn/hypernetwork_benchmark_peer.py --threads 1

Prints one JSON line; "ups" is forward+backward passes per second (wall) and "ups_cpu" per
CPU-second of this process.
"""
import argparse
import json
import os
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

N_HID, N_BOT = 256, 32
N_GEN = N_BOT * N_HID + N_BOT + N_HID * N_BOT + N_HID


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--batch", type=int, default=240)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=5.0)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    hnet = nn.Sequential(nn.Linear(8, 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(), nn.Linear(64, N_GEN))
    z = torch.randn(a.batch, 8, requires_grad=True)
    h = torch.randn(a.batch, N_HID, requires_grad=True)

    def step():
        w = hnet(z)
        o = 0
        w1 = w[:, o:o + N_BOT * N_HID].view(-1, N_BOT, N_HID); o += N_BOT * N_HID
        b1 = w[:, o:o + N_BOT]; o += N_BOT
        w2 = w[:, o:o + N_HID * N_BOT].view(-1, N_HID, N_BOT); o += N_HID * N_BOT
        b2 = w[:, o:o + N_HID]
        u = F.relu(torch.bmm(w1, h.unsqueeze(-1)).squeeze(-1) + b1)
        out = F.relu(h + torch.bmm(w2, u.unsqueeze(-1)).squeeze(-1) + b2)
        hnet.zero_grad(set_to_none=True)
        z.grad = None
        h.grad = None
        out.sum().backward()

    for _ in range(5):
        step()
    n, t0, c0 = 0, time.perf_counter(), os.times()
    while time.perf_counter() - t0 < a.seconds:
        step()
        n += 1
    dt, c1 = time.perf_counter() - t0, os.times()
    cpu = (c1.user + c1.system) - (c0.user + c0.system)
    print(json.dumps({"impl": "pytorch", "mode": "hyper_adapter_fwd_bwd", "batch": a.batch,
                      "threads": a.threads, "iterations": n, "seconds": round(dt, 3),
                      "ups": round(n / dt, 2), "ups_cpu": round(n / cpu, 2),
                      "torch": torch.__version__}))


if __name__ == "__main__":
    main()
