#!/usr/bin/env python3
"""PyTorch peer of nn/hypernetwork_benchmark.cc (BM_HyperAdapterForwardBackward): batch 240,
z 8 -> 64 -> 64 -> 16 672 generated adapter weights (W1 32x256, b1, W2 256x32, b2) applied to a
256-wide h as h <- relu(h + A(h)) with torch.bmm, forward and backward into the hypernetwork,
z and h; --factored writes ctxrl's contraction order (nn/internal/generated_adapter.h) in torch
ops instead. Run it with peer.sh's environment:

  taskset -c 1 bench/run_peer.sh nn/hypernetwork_benchmark_peer.py --threads 1 [--factored]

Prints one JSON line; "ups" is forward+backward passes per second (wall) and "ups_cpu" per
CPU-second of this process.
"""
import argparse

import torch
import torch.nn as nn
import torch.nn.functional as F

from peer_timing import measure, report

N_HID, N_BOT = 256, 32
N_GEN = N_BOT * N_HID + N_BOT + N_HID * N_BOT + N_HID


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--batch", type=int, default=240)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--factored", action="store_true",
                   help="ctxrl's contraction order (nn/internal/generated_adapter.h) in torch ops")
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    hnet = nn.Sequential(nn.Linear(8, 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(), nn.Linear(64, N_GEN))
    z = torch.randn(a.batch, 8, requires_grad=True)
    h = torch.randn(a.batch, N_HID, requires_grad=True)

    def factored_output():
        # the generated weights are never formed: W1·h = sum_j u_j (W1_j·h) as h @ P, and
        # W2·r = (r ⊗ u) @ W2-rows, on the output layer's rows as nn/internal/generated_adapter.cc
        u = hnet[:4](z)
        wt, c = hnet[4].weight, hnet[4].bias
        k, f, m = N_BOT, N_HID, u.shape[1]
        o = 0
        w1, c1 = wt[o:o + k * f], c[o:o + k * f]; o += k * f
        wb1, cb1 = wt[o:o + k], c[o:o + k]; o += k
        w2, c2 = wt[o:o + f * k], c[o:o + f * k]; o += f * k
        wb2, cb2 = wt[o:o + f], c[o:o + f]
        t = (h @ w1.view(k, f, m).permute(1, 0, 2).reshape(f, k * m)).view(-1, k, m)
        r = F.relu((t * u.unsqueeze(1)).sum(-1) + h @ c1.view(k, f).t() + u @ wb1.t() + cb1)
        x = (r.unsqueeze(2) * u.unsqueeze(1)).reshape(-1, k * m)
        return F.relu(h + x @ w2.view(f, k * m).t() + r @ c2.view(f, k).t() + u @ wb2.t() + cb2)

    def step():
        if a.factored:
            out = factored_output()
            hnet.zero_grad(set_to_none=True)
            z.grad = None
            h.grad = None
            out.sum().backward()
            return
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

    report("hyper_adapter_fwd_bwd" + ("_factored" if a.factored else ""),
           {"batch": a.batch, "threads": a.threads}, measure(step, a.seconds, warmup=5))


if __name__ == "__main__":
    main()
