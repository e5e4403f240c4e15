#!/usr/bin/env python3
"""PyTorch peer of contextual/method_update_benchmark.cc: one SAC update of DR, Concat or DA,
written the way ctxrl runs them, so that the two can be compared in the same run.

CleanRL's SAC (actor and twin critics 256-256, log_std squashed into [-5, 2], tanh-Gaussian
actions, Polyak targets tau 0.005, Adam, learned alpha) on a batch of 240 rows: 20 blocks of 12,
each block one DI training context (mass, action factor), scaled onto [-1, 1] over the training
ranges. One "update" follows the paper's schedule: a critic step every update, two actor and two
temperature steps every second update, Polyak every update.

  concat  the scaled context is appended to the inputs of actor, critics and targets;
  da      actor, Q1 and Q2 each own a hypernetwork context -> 64 -> 64 -> 16 672 weights of a
          256 -> 32 -> 256 adapter after the trunk (h <- relu(h + A(h)), the trunk's last ReLU
          dropped); target critics hold Polyak copies. As in ctxrl, the weights are generated
          once per context block (20 per batch) and applied with one bmm per block.

  taskset -c 1 bench/run_peer.sh contextual/method_update_benchmark_peer.py --method da
Prints one JSON line ("ups": updates per second of wall time).
"""
import argparse

import torch
import torch.nn as nn
import torch.nn.functional as F

from peer_timing import measure, report

OBS, ACT, CONTEXTS, PER_CONTEXT, WIDTH, BOTTLENECK = 4, 2, 20, 12, 256, 32
N_GENERATED = BOTTLENECK * WIDTH + BOTTLENECK + WIDTH * BOTTLENECK + WIDTH  # 16 672


class HyperAdapter(nn.Module):
    """context [g, 2] -> adapter weights for g blocks; applied to h [g * r, 256]."""

    def __init__(self):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(2, 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(),
                                 nn.Linear(64, N_GENERATED))

    def forward(self, h, blocks):
        w = self.net(blocks)
        g, o = blocks.shape[0], 0
        w1 = w[:, o:o + BOTTLENECK * WIDTH].view(g, BOTTLENECK, WIDTH); o += BOTTLENECK * WIDTH
        b1 = w[:, o:o + BOTTLENECK].view(g, 1, BOTTLENECK); o += BOTTLENECK
        w2 = w[:, o:o + WIDTH * BOTTLENECK].view(g, WIDTH, BOTTLENECK); o += WIDTH * BOTTLENECK
        b2 = w[:, o:o + WIDTH].view(g, 1, WIDTH)
        x = h.view(g, -1, WIDTH)
        u = F.relu(torch.bmm(x, w1.transpose(1, 2)) + b1)
        return F.relu(x + torch.bmm(u, w2.transpose(1, 2)) + b2).view(-1, WIDTH)


class Net(nn.Module):
    """trunk 256-256 [+ adapter] -> heads; extra: the width appended to the input (concat)."""

    def __init__(self, inputs, heads, adapter):
        super().__init__()
        self.fc1, self.fc2 = nn.Linear(inputs, WIDTH), nn.Linear(WIDTH, WIDTH)
        self.heads = nn.ModuleList(nn.Linear(WIDTH, n) for n in heads)
        self.adapter = HyperAdapter() if adapter else None

    def forward(self, x, blocks):
        h = self.fc2(F.relu(self.fc1(x)))
        h = self.adapter(h, blocks) if self.adapter is not None else F.relu(h)
        return [head(h) for head in self.heads]


class Sac:
    def __init__(self, method):
        extra = 2 if method == "concat" else 0
        adapter = method == "da"
        self.method = method
        self.actor = Net(OBS + extra, [ACT, ACT], adapter)
        self.q = [Net(OBS + ACT + extra, [1], adapter) for _ in range(2)]
        self.q_target = [Net(OBS + ACT + extra, [1], adapter) for _ in range(2)]
        for q, t in zip(self.q, self.q_target):
            t.load_state_dict(q.state_dict())
        self.q_opt = torch.optim.Adam([p for q in self.q for p in q.parameters()], lr=3e-4)
        self.a_opt = torch.optim.Adam(self.actor.parameters(), lr=3e-4)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.al_opt = torch.optim.Adam([self.log_alpha], lr=3e-4)
        self.updates = 0

    def inputs(self, x, c):
        return torch.cat([x, c], 1) if self.method == "concat" else x

    def policy(self, s, c, blocks):
        mean, log_std = self.actor(self.inputs(s, c), blocks)
        log_std = -5.0 + 3.5 * (torch.tanh(log_std) + 1)
        normal = torch.distributions.Normal(mean, log_std.exp())
        u = normal.rsample()
        a = torch.tanh(u)
        log_prob = (normal.log_prob(u) - torch.log(1 - a.pow(2) + 1e-6)).sum(1, keepdim=True)
        return a, log_prob

    def critic(self, net, s, a, c, blocks):
        return net(self.inputs(torch.cat([s, a], 1), c), blocks)[0]

    def update(self, b):
        s, a, r, s2, c, blocks = b["s"], b["a"], b["r"], b["s2"], b["c"], b["blocks"]
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            a2, logp2 = self.policy(s2, c, blocks)
            q2 = torch.min(*(self.critic(t, s2, a2, c, blocks) for t in self.q_target))
            y = r + 0.99 * (q2 - alpha * logp2)
        loss = sum(F.mse_loss(self.critic(q, s, a, c, blocks), y) for q in self.q)
        self.q_opt.zero_grad()
        loss.backward()
        self.q_opt.step()
        if self.updates % 2 == 0:
            for _ in range(2):
                pi, logp = self.policy(s, c, blocks)
                q_pi = torch.min(*(self.critic(q, s, pi, c, blocks) for q in self.q))
                actor_loss = (alpha * logp - q_pi).mean()
                self.a_opt.zero_grad()
                actor_loss.backward()
                self.a_opt.step()
                with torch.no_grad():
                    _, logp = self.policy(s, c, blocks)
                alpha_loss = (-self.log_alpha.exp() * (logp - ACT)).mean()
                self.al_opt.zero_grad()
                alpha_loss.backward()
                self.al_opt.step()
        with torch.no_grad():
            for q, t in zip(self.q, self.q_target):
                for p, tp in zip(q.parameters(), t.parameters()):
                    tp.mul_(0.995).add_(0.005 * p)
        self.updates += 1


def batch():
    g = torch.Generator().manual_seed(0)
    b = CONTEXTS * PER_CONTEXT
    # DI-like training contexts, already scaled onto [-1, 1]: mass evenly spread, action factor
    blocks = torch.stack([torch.linspace(-1, 1, CONTEXTS),
                          torch.tensor([(-1.0) ** i for i in range(CONTEXTS)])], 1)
    return dict(s=torch.randn(b, OBS, generator=g), a=torch.rand(b, ACT, generator=g) * 2 - 1,
                r=torch.rand(b, 1, generator=g), s2=torch.randn(b, OBS, generator=g),
                c=blocks.repeat_interleave(PER_CONTEXT, 0), blocks=blocks)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--method", choices=["dr", "concat", "da"], default="dr")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=5)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    sac, b = Sac(args.method), batch()
    rates = measure(lambda: sac.update(b), args.seconds, warmup=4)
    report(f"update_{args.method}", {"threads": args.threads, "batch": 240}, rates)


if __name__ == "__main__":
    main()
