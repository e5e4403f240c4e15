#!/usr/bin/env python3
"""PyTorch peer of nn/mlp_step_benchmark.cc: one MLP (in -> 256 -> 256 -> 1, batch 240)
forward + MSE + backward + Adam step. Prints one JSON line: "ups" steps per second of wall
time, "ups_cpu" per CPU-second (on a shared machine compare CPU-time rates). Run it with
peer.sh's environment: taskset -c 1 bench/run_peer.sh [--same-blas-kernels] nn/mlp_step_peer.py"""
import argparse

import torch
import torch.nn as nn
import torch.nn.functional as F

from peer_timing import measure, report

p = argparse.ArgumentParser()
p.add_argument("--batch", type=int, default=240)
p.add_argument("--inp", type=int, default=30)
p.add_argument("--hidden", type=int, default=256)
p.add_argument("--threads", type=int, default=1)
p.add_argument("--seconds", type=float, default=5.0)
a = p.parse_args()
torch.set_num_threads(a.threads)
torch.manual_seed(0)
net = nn.Sequential(nn.Linear(a.inp, a.hidden), nn.ReLU(), nn.Linear(a.hidden, a.hidden), nn.ReLU(),
                    nn.Linear(a.hidden, 1))
opt = torch.optim.Adam(net.parameters(), lr=3e-4)
x, y = torch.randn(a.batch, a.inp), torch.randn(a.batch, 1)

def step():
    opt.zero_grad()
    F.mse_loss(net(x), y).backward()
    opt.step()

report("mlp_step", {"batch": a.batch, "inp": a.inp, "threads": a.threads},
       measure(step, a.seconds, warmup=50))
