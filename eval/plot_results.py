"""Figures of a ctxrl report, drawn with matplotlib from the CSV tables //eval:aggregate wrote.

  iqm.{png,svg}              IQM of normalised scores with 95% CIs per context set (paper Fig. 2)
  learning_curves.{png,svg}  AER mean +- std over seeds vs. vector steps, env x context set
  poi.{png,svg}              P(row > column) per context set, annotated with the CI
  tsne_<env>.{png,svg}       t-SNE of z coloured by context instance, one panel per method (Fig. 3)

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
SET_TITLES = {"train": r"$C_{train}$", "eval_in": r"$C_{eval,in}$", "eval_out": r"$C_{eval,out}$"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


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
        ax.set_yticklabels(methods)
        ax.invert_yaxis()
        ax.set_title(SET_TITLES[set_name])
        ax.margins(x=0.15)
        ax.set_xlabel("IQM normalised score")
        ax.grid(axis="x", alpha=0.3)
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
    tsne = read_csv(os.path.join(args.tables, "tsne.csv"))
    written += plot_tsne(tsne, args.out)
    for stem in written:
        print(f"wrote {os.path.join(args.out, stem)}.png and .svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
