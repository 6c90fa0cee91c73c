#!/usr/bin/python3
"""The fragment-size curves of several runs side by side, and their P20/P50/P80.

Usage:  /usr/bin/python3 scripts/plot_fragment_curves.py RESULTS_FOLDER [RESULTS_FOLDER ...]
            [--out FOLDER] [--labels A B ...]

Each RESULTS_FOLDER is a run's results/<scene name> folder with passing.csv (the passing curve
at the last output time) and fragments.json (P20/P50/P80 at the end), as solid_solver writes
them (docs/FRAGMENTS.md §4). Writes fragment_curves.png into --out (default: the first
folder's plots/) and prints one line per run: name, fragments, P20, P50, P80 (m). Made for
the bench fired in sequence against the same bench fired at once (docs/EXAMPLES.md, "A bench
of three holes fired in sequence"):

  /usr/bin/python3 scripts/plot_fragment_curves.py results/bench-three-holes \\
      results/bench-three-holes-simultaneous

Needs Debian's python3-matplotlib (scripts/install-deps.sh installs it).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def last_curve(path):
    """(sizes, passing) of the last time in passing.csv."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows; did the run reach an output time with a fragment?")
    t_last = max(float(r["t_s"]) for r in rows)
    rows = [r for r in rows if float(r["t_s"]) == t_last]
    return [float(r["size_m"]) for r in rows], [float(r["passing"]) for r in rows]


def percentiles(path):
    with open(path) as f:
        d = json.load(f)
    return d.get("fragments", 0), d["P20_m"], d["P50_m"], d["P80_m"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", nargs="+", help="results folders (results/<scene name>)")
    ap.add_argument("--out", help="folder for fragment_curves.png (default: <first>/plots)")
    ap.add_argument("--labels", nargs="*", help="legend labels, one per folder")
    args = ap.parse_args()
    labels = args.labels or [os.path.basename(os.path.normpath(r)) for r in args.results]
    if len(labels) != len(args.results):
        sys.exit(f"--labels: {len(labels)} labels for {len(args.results)} folders; give one each")
    out = args.out or os.path.join(args.results[0], "plots")
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    print(f"{'run':40s} {'fragments':>9s} {'P20 (m)':>9s} {'P50 (m)':>9s} {'P80 (m)':>9s}")
    for folder, label in zip(args.results, labels):
        for name in ("passing.csv", "fragments.json"):
            if not os.path.exists(os.path.join(folder, name)):
                sys.exit(f"{folder}: no {name}; run the scene with a fracture model first")
        x, p = last_curve(os.path.join(folder, "passing.csv"))
        n, p20, p50, p80 = percentiles(os.path.join(folder, "fragments.json"))
        print(f"{label:40s} {n:9d} {p20:9.4f} {p50:9.4f} {p80:9.4f}")
        line, = ax.step(x, [100 * v for v in p], where="post", label=label)
        for q, v in ((20, p20), (50, p50), (80, p80)):
            ax.plot([v], [q], "o", color=line.get_color(), ms=4)
    ax.set_xscale("log")
    ax.set_xlabel("sieve size x = sqrt(area) (m)")
    ax.set_ylabel("passing (% of mass)")
    ax.set_title("fragment-size curves (dots: P20, P50, P80)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    path = os.path.join(out, "fragment_curves.png")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
