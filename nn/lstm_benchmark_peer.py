#!/usr/bin/env python3
"""PyTorch peer of nn/lstm_benchmark.cc (BM_LstmEncoderForwardBackward): torch.nn.LSTM(32, 32)
over batch 240 x 25 tokens x 32 features, forward to the final h, sum, backward into the
weights and the input (no optimizer). Run it with peer.sh's environment:

  taskset -c 1 bench/run_peer.sh nn/lstm_benchmark_peer.py --threads 1

Prints one JSON line; "ups" is forward+backward passes per second (wall) and "ups_cpu" per
CPU-second of this process.
"""
import argparse

import torch
import torch.nn as nn

from peer_timing import measure, report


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

    report("lstm_encoder_fwd_bwd",
           {"batch": a.batch, "tokens": a.tokens, "width": a.width, "threads": a.threads},
           measure(step, a.seconds, warmup=20))


if __name__ == "__main__":
    main()
