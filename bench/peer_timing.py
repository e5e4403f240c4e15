"""Timing shared by the PyTorch peers beside the benchmarks (run them through bench/run_peer.sh)."""
import json
import os
import time

import torch


def measure(step, seconds, warmup):
    """Runs step() `warmup` times, then for `seconds`; returns the rates ("ups": calls per
    second of wall time, "ups_cpu": per CPU-second of this process)."""
    for _ in range(warmup):
        step()
    n, t0, c0 = 0, time.perf_counter(), os.times()
    while time.perf_counter() - t0 < seconds:
        step()
        n += 1
    dt, c1 = time.perf_counter() - t0, os.times()
    cpu = (c1.user + c1.system) - (c0.user + c0.system)
    return {"iterations": n, "seconds": round(dt, 3), "ups": round(n / dt, 2),
            "ups_cpu": round(n / cpu, 2)}


def report(mode, settings, rates):
    """Prints the one JSON line every peer prints."""
    print(json.dumps({"impl": "pytorch", "mode": mode, **settings, **rates,
                      "torch": torch.__version__}))
