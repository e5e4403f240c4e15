"""Figures of a ctxrl report, drawn with matplotlib from the CSV tables //eval:aggregate wrote.

  iqm.{png,svg}              IQM of normalised scores with 95% CIs per context set (paper Fig. 2)
  learning_curves.{png,svg}  AER mean +- std over seeds vs. vector steps, env x context set
  poi.{png,svg}              P(row > column) per context set, annotated with the CI
  profiles.{png,svg}         performance profiles: fraction of runs above tau, with bands
  tsne_<env>.{png,svg}       t-SNE of z coloured by context instance, one panel per method (Fig. 3)
  heatmap_<env>.{png,svg}    each context's return at the last evaluation on its two parameters
  diagnostics_<env>.{png,svg} losses and alpha over updates, mean over seeds per method

and lists them in the report's index.md (between the markers eval/report_index.h writes).

Usage: python3 plot_results.py --tables=DIR --out=DIR
Run by //eval:aggregate with /usr/bin/python3 (Debian's python3-matplotlib); see eval/BUILD.
"""

import argparse
import collections
import csv
import os
import sys
import tempfile

# matplotlib wants a writable config dir; a sandboxed test HOME may be read-only
os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="ctxrl_mpl_"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SETS = ["train", "eval_in", "eval_out"]
SET_MARKERS = {"train": "o", "eval_in": "s", "eval_out": "^"}
FIGURES_BEGIN = "<!-- figures: eval/plot_results.py writes this list -->"
FIGURES_END = "<!-- end of figures -->"
SET_TITLES = {"train": r"$C_{train}$", "eval_in": r"$C_{eval,in}$", "eval_out": r"$C_{eval,out}$"}


def read_csv(path):
    """The rows of a CSV table; none when the file is missing (tables of an older report)."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plural(count, noun):
    """"1 seed", "2 seeds"."""
    return f"{count} {noun}{'' if int(count) == 1 else 's'}"


def ordered(values):
    """Unique values in first-seen order (the C++ side already wrote them in paper order)."""
    return list(dict.fromkeys(values))


def save(fig, out_dir, stem):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out_dir, f"{stem}.{ext}"), bbox_inches="tight", dpi=150)
    plt.close(fig)


def method_colors(methods):
    cmap = plt.get_cmap("tab10")
    return {m: cmap(i % 10) for i, m in enumerate(methods)}


def plot_iqm(rows, out_dir):
    methods = ordered(r["method"] for r in rows)
    colors = method_colors(methods)
    fig, axes = plt.subplots(1, len(SETS), figsize=(4 * len(SETS), 0.45 * len(methods) + 1.2),
                             sharey=True)
    for ax, set_name in zip(np.atleast_1d(axes), SETS):
        by_method = {r["method"]: r for r in rows if r["set"] == set_name}
        for i, m in enumerate(methods):
            if m not in by_method:
                continue
            r = by_method[m]
            point, lo, hi = float(r["iqm"]), float(r["iqm_lower"]), float(r["iqm_upper"])
            ax.barh(i, hi - lo, left=lo, height=0.6, color=colors[m], alpha=0.75)
            ax.vlines(point, i - 0.3, i + 0.3, color="black", linewidth=1.5)
        ax.set_yticks(range(len(methods)))
        # what each interval rests on: one of a single seed is the point itself
        labels = []
        for m in methods:
            r = by_method.get(m)
            labels.append(f"{m}\n{plural(r['num_runs'], 'seed')} × {plural(r['num_envs'], 'env')}"
                          if r else m)
        ax.set_yticklabels(labels, fontsize="small")
        for tick, m in zip(ax.get_yticklabels(), methods):
            if m in by_method and int(by_method[m]["num_runs"]) < 3:
                tick.set_color("firebrick")
        ax.invert_yaxis()
        ax.set_title(SET_TITLES[set_name])
        ax.margins(x=0.15)
        ax.set_xlabel("IQM normalised score")
        ax.grid(axis="x", alpha=0.3)
    if any(int(r["num_runs"]) < 3 for r in rows):
        fig.suptitle("red: fewer than 3 seeds per env, the interval understates the spread over "
                     "seeds (one seed: no interval at all)", color="firebrick", fontsize="small")
    fig.tight_layout()
    save(fig, out_dir, "iqm")


def plot_curves(rows, out_dir):
    envs = ordered(r["env"] for r in rows)
    methods = ordered(r["method"] for r in rows)
    colors = method_colors(methods)
    fig, axes = plt.subplots(len(envs), len(SETS), figsize=(4 * len(SETS), 2.8 * len(envs)),
                             squeeze=False)
    series = collections.defaultdict(list)
    for r in rows:
        series[(r["env"], r["method"], r["set"])].append(
            (int(r["step"]), float(r["mean"]), float(r["std"])))
    for ei, env in enumerate(envs):
        for si, set_name in enumerate(SETS):
            ax = axes[ei][si]
            for m in methods:
                points = sorted(series.get((env, m, set_name), []))
                if not points:
                    continue
                steps, mean, std = (np.array(v) for v in zip(*points))
                ax.plot(steps, mean, color=colors[m], label=m)
                ax.fill_between(steps, mean - std, mean + std, color=colors[m], alpha=0.2)
            ax.set_title(f"{env} — {SET_TITLES[set_name]}")
            ax.set_xlabel("vector steps")
            ax.set_ylabel("AER")
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize="small")
    fig.tight_layout()
    save(fig, out_dir, "learning_curves")


def plot_poi(rows, out_dir):
    methods = ordered([r["method_x"] for r in rows] + [r["method_y"] for r in rows])
    n = len(methods)
    fig, axes = plt.subplots(1, len(SETS), figsize=(1.4 * n * len(SETS) + 2, 1.3 * n + 1.5),
                             squeeze=False)
    fig.subplots_adjust(wspace=0.35)
    for k, (ax, set_name) in enumerate(zip(axes[0], SETS)):
        grid = np.full((n, n), np.nan)
        labels = [["" for _ in range(n)] for _ in range(n)]
        for r in rows:
            if r["set"] != set_name:
                continue
            i, j = methods.index(r["method_x"]), methods.index(r["method_y"])
            grid[i, j] = float(r["poi"])
            labels[i][j] = f"{float(r['poi']):.2f}\n[{float(r['poi_lower']):.2f}, " \
                           f"{float(r['poi_upper']):.2f}]"
        image = ax.imshow(grid, vmin=0, vmax=1, cmap="RdBu")
        for i in range(n):
            for j in range(n):
                if labels[i][j]:
                    # white on the saturated ends of the colour map, black in the middle
                    color = "white" if abs(grid[i, j] - 0.5) > 0.3 else "black"
                    ax.text(j, i, labels[i][j], ha="center", va="center", fontsize=7,
                            color=color)
        ax.set_xticks(range(n))
        ax.set_xticklabels(methods, rotation=45, ha="right")
        ax.set_yticks(range(n))
        ax.set_yticklabels(methods)
        ax.set_xlabel("Y")
        if k == 0:
            ax.set_ylabel("X")
        ax.set_title(f"P(X > Y), {SET_TITLES[set_name]}")
    fig.colorbar(image, ax=axes[0].tolist(), shrink=0.8)
    save(fig, out_dir, "poi")


def plot_tsne(rows, out_dir):
    written = []
    for env in ordered(r["env"] for r in rows):
        env_rows = [r for r in rows if r["env"] == env]
        methods = ordered(r["method"] for r in env_rows)
        fig, axes = plt.subplots(1, len(methods), figsize=(4 * len(methods), 4), squeeze=False)
        for ax, m in zip(axes[0], methods):
            pts = [r for r in env_rows if r["method"] == m]
            x = np.array([float(r["x"]) for r in pts])
            y = np.array([float(r["y"]) for r in pts])
            c = np.array([int(r["context_index"]) for r in pts])
            scatter = ax.scatter(x, y, c=c, cmap="tab20", s=4, alpha=0.8)
            ax.set_title(f"{m} (seed {pts[0]['seed']})")
            ax.set_xticks([])
            ax.set_yticks([])
        handles, labels = scatter.legend_elements()
        axes[0][-1].legend(handles, [f"context {l}" for l in labels], fontsize="x-small",
                           loc="center left", bbox_to_anchor=(1.0, 0.5))
        fig.suptitle(f"t-SNE of z, {env}")
        save(fig, out_dir, f"tsne_{env}")
        written.append(f"tsne_{env}")
    return written


def plot_profiles(rows, out_dir):
    methods = ordered(r["method"] for r in rows)
    colors = method_colors(methods)
    fig, axes = plt.subplots(1, len(SETS), figsize=(4.2 * len(SETS), 3.6), sharey=True,
                             squeeze=False)
    for ax, set_name in zip(axes[0], SETS):
        for m in methods:
            pts = sorted((float(r["tau"]), float(r["fraction"]), float(r["lower"]),
                          float(r["upper"])) for r in rows
                         if r["set"] == set_name and r["method"] == m)
            if not pts:
                continue
            tau, frac, lo, hi = (np.array(v) for v in zip(*pts))
            runs = next(r["num_runs"] for r in rows if r["set"] == set_name and r["method"] == m)
            ax.plot(tau, frac, color=colors[m], label=f"{m} ({plural(runs, 'seed')}/env)")
            ax.fill_between(tau, lo, hi, color=colors[m], alpha=0.2, linewidth=0)
        ax.set_title(SET_TITLES[set_name])
        ax.set_xlabel(r"normalised score $\tau$")
        ax.set_xlim(0, 1)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"fraction of runs with score $> \tau$")
    axes[0][-1].legend(fontsize="x-small", loc="upper right")
    fig.tight_layout()
    save(fig, out_dir, "profiles")


def plot_heatmaps(rows, out_dir):
    """One figure per env: a panel per method, each context a marker on its two parameters
    (marker shape: the set), coloured by its mean return at the last evaluation; one colour
    scale per env, so panels compare."""
    written = []
    for env in ordered(r["env"] for r in rows):
        env_rows = [r for r in rows if r["env"] == env]
        methods = ordered(r["method"] for r in env_rows)
        values = np.array([float(r["mean_return"]) for r in env_rows])
        finite = values[np.isfinite(values)]
        vmin, vmax = (finite.min(), finite.max()) if finite.size else (0.0, 1.0)
        if vmin == vmax:
            vmin, vmax = vmin - 0.5, vmax + 0.5
        ncols = min(len(methods), 4)
        nrows = (len(methods) + ncols - 1) // ncols
        fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.2 * nrows),
                                 squeeze=False, sharex=True, sharey=True)
        x_name = env_rows[0]["param_x"] or "context"
        y_name = env_rows[0]["param_y"]
        image = None
        for k, m in enumerate(methods):
            ax = axes[k // ncols][k % ncols]
            for set_name in SETS:
                pts = [r for r in env_rows if r["method"] == m and r["set"] == set_name]
                if not pts:
                    continue
                x = [float(r["x"]) if r["x"] else float(r["context_index"]) for r in pts]
                y = [float(r["y"]) if r["y"] else 0.0 for r in pts]
                c = [float(r["mean_return"]) for r in pts]
                image = ax.scatter(x, y, c=c, cmap="viridis", vmin=vmin, vmax=vmax, s=70,
                                   marker=SET_MARKERS[set_name], edgecolors="black",
                                   linewidths=0.4, label=set_name)
            seeds = max(int(r["num_seeds"]) for r in env_rows if r["method"] == m)
            step = max(int(r["step"]) for r in env_rows if r["method"] == m)
            ax.set_title(f"{m} ({plural(seeds, 'seed')}, step {step})",
                         fontsize="small")
            if k + ncols >= len(methods):  # no panel below: this one carries the x axis
                ax.set_xlabel(x_name)
                ax.xaxis.set_tick_params(labelbottom=True)
            if k % ncols == 0:
                ax.set_ylabel(y_name)
            ax.grid(alpha=0.3)
        for k in range(len(methods), nrows * ncols):
            axes[k // ncols][k % ncols].set_visible(False)
        axes[0][0].legend(fontsize="x-small", loc="best")
        if image is not None:
            fig.colorbar(image, ax=axes.ravel().tolist(), shrink=0.8,
                         label="mean episode return")
        fig.suptitle(f"Return per context at the last evaluation, {env}")
        save(fig, out_dir, f"heatmap_{env}")
        written.append(f"heatmap_{env}")
    return written


# the diagnostics worth a panel, in this order, when a run reports them (SAC's, then Amago's)
DIAGNOSTIC_PANELS = ["critic_loss", "actor_loss", "alpha", "alpha_loss", "method_loss", "loss",
                     "dpg_loss"]


def plot_diagnostics(rows, out_dir):
    """One figure per env: a panel per loss (and alpha), a line per method, the mean over
    seeds at each update (NaN values, as DMA*-SH's per-critic losses, are left out)."""
    written = []
    for env in ordered(r["env"] for r in rows):
        series = collections.defaultdict(lambda: collections.defaultdict(list))
        for r in rows:
            if r["env"] == env and r["name"] in DIAGNOSTIC_PANELS:
                series[(r["name"], r["method"])][int(r["update"])].append(float(r["value"]))
        names = [n for n in DIAGNOSTIC_PANELS if any(k[0] == n for k in series)]
        if not names:
            continue
        methods = ordered(r["method"] for r in rows if r["env"] == env)
        colors = method_colors(methods)
        fig, axes = plt.subplots(1, len(names), figsize=(3.6 * len(names), 3.2), squeeze=False)
        for ax, name in zip(axes[0], names):
            positive = True
            for m in methods:
                by_update = series.get((name, m))
                if not by_update:
                    continue
                updates = sorted(by_update)
                mean = np.array([np.nanmean(by_update[u]) if np.isfinite(by_update[u]).any()
                                 else np.nan for u in updates])
                positive = positive and bool(np.all(mean[np.isfinite(mean)] > 0))
                ax.plot(updates, mean, color=colors[m], label=m)
            if positive:
                ax.set_yscale("log")
            ax.set_title(name)
            ax.set_xlabel("updates")
            ax.grid(alpha=0.3)
        axes[0][0].legend(fontsize="x-small")
        fig.suptitle(f"Training diagnostics, {env} (mean over seeds)")
        fig.tight_layout()
        save(fig, out_dir, f"diagnostics_{env}")
        written.append(f"diagnostics_{env}")
    return written


def describe(stem):
    """One line on what a figure shows, for index.md."""
    if stem.startswith("tsne_"):
        return f"t-SNE of one run's z per method on {stem[5:]}, coloured by context (Fig. 3)"
    if stem.startswith("heatmap_"):
        return (f"each context's mean return at the last evaluation on {stem[8:]}, on its two "
                "parameters, a panel per method (marker: the context set)")
    if stem.startswith("diagnostics_"):
        return (f"losses and alpha over updates on {stem[12:]}, mean over seeds per method "
                "(log scale where positive)")
    return {
        "iqm": "IQM of the normalised scores per set and method with 95% CIs, each bar "
               "labelled with the seeds and envs it rests on (Fig. 2)",
        "learning_curves": "AER mean ± std over seeds against vector steps, env × set",
        "poi": "P(X > Y) of every method pair per set, with the CIs",
        "profiles": "performance profiles: the fraction of runs whose normalised score exceeds "
                    "τ, per set and method, with 95% bootstrap bands",
    }[stem]


def write_index(out_dir, written):
    """Lists the figures drawn in index.md, between the markers the report left there."""
    path = os.path.join(out_dir, "index.md")
    if not os.path.exists(path):
        return
    with open(path) as f:
        text = f.read()
    begin, end = text.find(FIGURES_BEGIN), text.find(FIGURES_END)
    if begin < 0 or end < begin:
        return
    lines = [f"- [{stem}.png]({stem}.png) ([svg]({stem}.svg)): {describe(stem)}"
             for stem in written]
    body = "\n".join(lines) if lines else "No figure: the tables hold nothing to draw."
    text = text[:begin + len(FIGURES_BEGIN)] + "\n" + body + "\n" + text[end:]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tables", required=True, help="directory with the report's CSV files")
    parser.add_argument("--out", required=True, help="directory for the figures")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    written = []
    iqm = read_csv(os.path.join(args.tables, "iqm.csv"))
    if iqm:
        plot_iqm(iqm, args.out)
        written.append("iqm")
    curves = read_csv(os.path.join(args.tables, "learning_curves.csv"))
    if curves:
        plot_curves(curves, args.out)
        written.append("learning_curves")
    poi = read_csv(os.path.join(args.tables, "poi.csv"))
    if poi:
        plot_poi(poi, args.out)
        written.append("poi")
    profiles = read_csv(os.path.join(args.tables, "profiles.csv"))
    if profiles:
        plot_profiles(profiles, args.out)
        written.append("profiles")
    tsne = read_csv(os.path.join(args.tables, "tsne.csv"))
    written += plot_tsne(tsne, args.out)
    written += plot_heatmaps(read_csv(os.path.join(args.tables, "heatmap.csv")), args.out)
    written += plot_diagnostics(read_csv(os.path.join(args.tables, "diagnostics.csv")), args.out)
    write_index(args.out, written)
    for stem in written:
        print(f"wrote {os.path.join(args.out, stem)}.png and .svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
