#!/usr/bin/env python3
"""PyTorch peer of rl/amago/amago_update_benchmark.cc: one Amago update (or one acting step),
written the way ctxrl runs it, so that the two can be compared in the same run.

AMAGO-2's MultiTaskAgent on a shared backbone (rl/amago/amago_agent.h), AmagoConfig's defaults:
  backbone  per step [o, r_prev, a_prev] -> InputNorm -> 512 -> 512 -> 256 (leaky ReLU) ->
            LayerNorm -> GRU 2 x 256 (state zeroed before episode starts inside the sequence:
            one input projection for all steps, then a step loop, as ctxrl) -> Linear 256 ->
            LayerNorm
  actor     256 -> 256 -> 256 -> 7 heads x (mean, log std) of a tanh-Gaussian
  critics   4 members x 7 discounts, 256 -> 256 -> 128 bins (two-hot over symlog(+-1e5)), the
            first layer applied by parts (state part once per step); target actor and critics
            by Polyak (tau 0.003)
  update    no-grad values (Q(s, a), V from 3 actions, Q'(s', a')), TD targets 10 r + g d Q'
            (mean of 2 drawn members), two-hot labels, binary filter; then actor (filtered BC)
            + 10 * critic (cross-entropy) through the backbone, grad-norm clip 1, Polyak, AdamW
            (lr 1e-4, weight decay 1e-3)
on 20 sequences of K + 1 transitions: DI (obs 4, act 2, K = 24) or cartpole (obs 5, act 1,
K = 128).

  taskset -c 0 bench/run_peer.sh rl/amago/amago_update_benchmark_peer.py --env di
  taskset -c 0 bench/run_peer.sh rl/amago/amago_update_benchmark_peer.py --env di --mode act
Prints one JSON line ("ups": updates, or acting steps, per second of wall time).
"""
import argparse
import math

import torch
import torch.nn as nn
import torch.nn.functional as F

from peer_timing import measure, report

SHAPES = {"di": (4, 2, 24), "cartpole": (5, 1, 128)}
B, C, TD, BINS, KV = 20, 4, 2, 128, 3
GAMMAS = torch.tensor([0.1, 0.9, 0.95, 0.97, 0.99, 0.995, 0.999])
G = len(GAMMAS)


def symlog(x):
    return torch.sign(x) * torch.log1p(x.abs())


def symexp(x):
    return torch.sign(x) * torch.expm1(x.abs())


class Backbone(nn.Module):
    def __init__(self, inp):
        super().__init__()
        self.tstep = nn.Sequential(nn.Linear(inp, 512), nn.LeakyReLU(), nn.Linear(512, 512),
                                   nn.LeakyReLU(), nn.Linear(512, 256))
        self.tstep_norm = nn.LayerNorm(256)
        self.gru = nn.GRU(256, 256, 2, batch_first=True)
        self.out = nn.Linear(256, 256)
        self.out_norm = nn.LayerNorm(256)

    def forward(self, x, keep):
        h_in = self.tstep_norm(self.tstep(x))
        t = x.shape[1]
        for layer in range(2):
            w_ih, w_hh = getattr(self.gru, f"weight_ih_l{layer}"), getattr(self.gru, f"weight_hh_l{layer}")
            b_ih, b_hh = getattr(self.gru, f"bias_ih_l{layer}"), getattr(self.gru, f"bias_hh_l{layer}")
            projected = F.linear(h_in, w_ih, b_ih)
            h, steps = None, []
            for i in range(t):
                xr, xz, xn = projected[:, i].chunk(3, 1)
                if h is None:
                    hr, hz, hn = b_hh.chunk(3)
                else:
                    h = h * keep[:, i]
                    hr, hz, hn = F.linear(h, w_hh, b_hh).chunk(3, 1)
                r, z = torch.sigmoid(xr + hr), torch.sigmoid(xz + hz)
                n = torch.tanh(xn + r * hn)
                h = n - z * n if h is None else n + z * (h - n)
                steps.append(h)
            h_in = torch.stack(steps, 1)
        return self.out_norm(self.out(h_in))


class Actor(nn.Module):
    def __init__(self, act):
        super().__init__()
        self.act = act
        self.net = nn.Sequential(nn.Linear(256, 256), nn.LeakyReLU(), nn.Linear(256, 256),
                                 nn.LeakyReLU(), nn.Linear(256, 2 * act * G))

    def forward(self, s):
        mean, raw = self.net(s).view(s.shape[0], G, 2 * self.act).chunk(2, -1)
        return mean, -5.0 + 3.5 * (torch.tanh(raw) + 1)


class Critics(nn.Module):
    """C members; first layer by parts: W_s s once per state, W_g g + b per column, W_a a."""

    def __init__(self, act, out):
        super().__init__()
        inp = 256 + 1 + act
        def u(shape, bound):
            return nn.Parameter(torch.empty(shape).uniform_(-bound, bound))
        self.w_state = u((C, 256, 256), math.sqrt(3 / inp))
        self.w_gamma = u((C, 1, 256), math.sqrt(3 / inp))
        self.w_action = u((C, act, 256), math.sqrt(3 / inp))
        self.b_in = u((C, 1, 256), math.sqrt(1 / inp))
        self.w2, self.b2 = u((C, 256, 256), math.sqrt(3 / 256)), u((C, 1, 256), math.sqrt(1 / 256))
        self.w3, self.b3 = u((C, 256, out), math.sqrt(3 / 256)), u((C, 1, out), math.sqrt(1 / 256))

    def forward(self, s, a, g):
        # s [R, D], a [R, M or 1, A], g [M, 1] -> [C, R, M, out]
        r, m = s.shape[0], g.shape[0]
        hs = torch.matmul(s, self.w_state).view(C, r, 1, -1)
        ha = torch.matmul(a.clamp(-0.999, 0.999).reshape(-1, a.shape[-1]), self.w_action)
        hg = (torch.matmul(g, self.w_gamma) + self.b_in).view(C, 1, m, -1)
        h = F.leaky_relu(hs + ha.view(C, r, a.shape[1], -1) + hg).view(C, r * m, -1)
        h = F.leaky_relu(torch.bmm(h, self.w2) + self.b2)
        return (torch.bmm(h, self.w3) + self.b3).view(C, r, m, -1)


def safe_probs(logits):
    c = torch.softmax(logits, -1).clamp(1e-6, 0.999)
    return c / c.sum(-1, keepdim=True)


class Amago:
    def __init__(self, env):
        obs, act, k = SHAPES[env]
        self.obs, self.action_dim, self.k = obs, act, k
        inp = obs + 1 + act
        self.backbone, self.actor, self.critics = Backbone(inp), Actor(act), Critics(act, BINS)
        self.target_actor, self.target_critics = Actor(act), Critics(act, BINS)
        self.target_actor.load_state_dict(self.actor.state_dict())
        self.target_critics.load_state_dict(self.critics.state_dict())
        self.params = [*self.backbone.parameters(), *self.actor.parameters(),
                       *self.critics.parameters()]
        self.opt = torch.optim.AdamW(self.params, lr=1e-4, weight_decay=1e-3)
        self.mu, self.nu, self.t = torch.zeros(inp), torch.ones(inp), 1.0
        self.bins = torch.linspace(symlog(torch.tensor(-1e5)), symlog(torch.tensor(1e5)), BINS)
        self.g = symlog(1 / (1 - GAMMAS).clamp(1e-6, 1)).view(G, 1)
        self.gv = self.g.repeat(KV, 1)

    def normalize(self, x):
        sigma = torch.sqrt(self.nu - self.mu ** 2 + 1e-5).nan_to_num(1e-3).clamp(1e-3, 1e6)
        return torch.where(sigma > 0.01, ((x - self.mu) / sigma).clamp(-1e4, 1e4), x - self.mu)

    def update_norm(self, x, valid):
        self.t += 1
        beta = 1e-4 / (1 - (1 - 1e-4) ** self.t)
        rows = x.reshape(-1, x.shape[-1])[valid.reshape(-1) > 0]
        self.mu = (1 - beta) * self.mu + beta * rows.mean(0)
        self.nu = (1 - beta) * self.nu + beta * (rows ** 2).mean(0)

    def values(self, critics, s, a, g, k):
        probs = safe_probs(critics(s, a, g))
        v = symexp((probs * self.bins).sum(-1))  # [C, R, k * G]
        return v.view(C, s.shape[0], k, G).mean(2)

    def labels(self, y):
        ys = symlog(y).unsqueeze(-1)
        below = ((self.bins <= ys).sum(-1) - 1).clamp(0, BINS - 1)
        above = (BINS - (self.bins > ys).sum(-1)).clamp(0, BINS - 1)
        equal = (below == above).unsqueeze(-1)
        d_below = torch.where(equal, 1.0, (self.bins[below].unsqueeze(-1) - ys).abs())
        d_above = torch.where(equal, 1.0, (self.bins[above].unsqueeze(-1) - ys).abs())
        total = d_below + d_above
        return (F.one_hot(below, BINS) * (d_above / total) +
                F.one_hot(above, BINS) * (d_below / total))

    def update(self, b):
        x, keep, a, r, d, valid = b["x"], b["keep"], b["a"], b["r"], b["d"], b["valid"]
        self.update_norm(x, b["step_valid"])
        x = self.normalize(x)
        rows = a.shape[0]
        with torch.no_grad():
            s = self.backbone(x, keep)
            cur, nxt = s[:, :-1].reshape(rows, -1), s[:, 1:].reshape(rows, -1)
            q_buf = self.values(self.critics, cur, a.unsqueeze(1), self.g, 1)
            mean, log_std = self.actor(cur)
            av = torch.tanh(mean.unsqueeze(1) + log_std.exp().unsqueeze(1) *
                            torch.randn(rows, KV, G, self.action_dim)).view(rows, KV * G, self.action_dim)
            value = self.values(self.critics, cur, av, self.gv, KV).mean(0)
            tm, tl = self.target_actor(nxt)
            an = torch.tanh(tm + tl.exp() * torch.randn_like(tm))
            q_next = self.values(self.target_critics, nxt, an, self.g, 1)  # [C, R, G]
            y_c = 10 * r.view(1, -1, 1) + GAMMAS.view(1, 1, G) * d.view(1, -1, 1) * q_next
            idx = torch.randint(0, C, (TD, rows, G))
            y = torch.gather(y_c, 0, idx).mean(0)
            labels = self.labels(y)
            n = valid.sum()
            w_actor = ((q_buf.mean(0) - value > 0).float() * valid.view(-1, 1) / (n * G))
            w_critic = valid.view(-1, 1) / (n * C * G)
            u = torch.atanh(a.clamp(-0.99, 0.99))
            log_jac = (2 * (math.log(2) - u - F.softplus(-2 * u))).sum(-1, keepdim=True)
        s = self.backbone(x, keep)
        cur = s[:, :-1].reshape(rows, -1)
        mean, log_std = self.actor(cur)
        log_normal = (-0.5 * ((u.unsqueeze(1) - mean) / log_std.exp()) ** 2 - log_std -
                      0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob = (log_normal - log_jac).clamp(-1e3, 1e3)
        actor_loss = -(w_actor * log_prob).sum()
        logits = self.critics(cur, a.unsqueeze(1), self.g)
        c = torch.softmax(logits, -1).clamp(1e-6, 0.999)
        log_p = torch.log(c) - torch.log(c.sum(-1, keepdim=True))
        critic_loss = (-(labels * log_p).sum(-1) * w_critic).sum()
        loss = actor_loss + 10 * critic_loss
        self.opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.params, 1.0)
        with torch.no_grad():
            for net, target in ((self.actor, self.target_actor), (self.critics, self.target_critics)):
                for p, tp in zip(net.parameters(), target.parameters()):
                    tp.mul_(0.997).add_(0.003 * p)
        self.opt.step()

    def act(self, x, keep):
        with torch.no_grad():
            s = self.backbone(self.normalize(x), keep)[:, -1]
            mean, log_std = self.actor(s)
            a = torch.tanh(mean[:, -1] + log_std[:, -1].exp() * torch.randn_like(mean[:, -1]))
            return (a + torch.rand(x.shape[0], 1) * torch.randn_like(a)).clamp(-1, 1)


def batch(env):
    obs, act, k = SHAPES[env]
    g = torch.Generator().manual_seed(0)
    l, t = k + 1, k + 2
    keep = torch.ones(B, t, 1)
    keep[:, 0] = 0
    keep[::4, k // 2] = 0  # every fourth row: an episode start inside the window
    valid = torch.ones(B, l)
    valid[::4, : k // 2] = 0
    return dict(x=torch.randn(B, t, obs + 1 + act, generator=g), keep=keep,
                a=torch.rand(B * l, act, generator=g) * 2 - 1,
                r=torch.rand(B * l, generator=g), d=torch.ones(B * l), valid=valid.view(-1),
                step_valid=torch.cat([valid, torch.ones(B, 1)], 1))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--env", choices=list(SHAPES), default="di")
    parser.add_argument("--mode", choices=["update", "act"], default="update")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=10)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    agent, b = Amago(args.env), batch(args.env)
    if args.mode == "update":
        rates = measure(lambda: agent.update(b), args.seconds, warmup=2)
    else:
        x, keep = b["x"][:, 1:], b["keep"][:, 1:]
        rates = measure(lambda: agent.act(x, keep), args.seconds, warmup=2)
    report(f"amago_{args.mode}_{args.env}", {"threads": args.threads, "sequences": B,
                                             "window": SHAPES[args.env][2]}, rates)


if __name__ == "__main__":
    main()
