#!/usr/bin/env python3
"""Figures of ODAMOT evaluations and runs, drawn with matplotlib (pinned in
scripts/deps/requirements.txt, installed in .venv by ./odamot).

Commands (what the C++ tools call; run them by hand with .venv/bin/python):

  plot_results.py eval --out DIR RUN.json [RUN.json ...]
      odamot-eval --json files (odamot-eval --plot DIR calls this), one per run:
        sequences.png           MOTA, HOTA and IDF1 per sequence and combined, one bar per run
        hota-alpha.png          HOTA, DetA and AssA of the combined counts against the
                                localisation threshold alpha, one line per run
        frames-RUN-SEQUENCE.png TP, FP, FN and ID switches in every frame of one sequence
  plot_results.py latency --out DIR [--title T] LATENCY.json
      the per-frame latencies odamot-log-results --timing --plot DIR writes to
      DIR/latency.json ({"stages": {"features": [ms, ...], ...}}):
        latency.png             one histogram per stage, with its mean and 95th percentile

Reuse from another tool (./odamot benchmark, say): either write a JSON file in
one of the two shapes above and run the command, or import the module and call
its drawing functions, which take plain lists and write one PNG each:

    sys.path.insert(0, str(ROOT / "scripts"))
    import plot_results
    plot_results.grouped_bars(path, title, categories, {"MOTA": {"run A": [...], ...}, ...})
    plot_results.curves(path, title, x, {"HOTA": {"run A": [...], ...}, ...}, xlabel)
    plot_results.histograms(path, title, {"stage": [samples...], ...}, unit)
    plot_results.frame_counts(path, title, frames, {"TP": [...], "FP": [...], ...})

The figures are deterministic: the Agg backend (no display needed), fixed sizes
and no date or version in the PNG metadata, so the same input gives the same bytes.
"""
import argparse
import json
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after choosing the backend)
from matplotlib.ticker import MaxNLocator  # noqa: E402

DPI = 100
PNG_METADATA = {"Software": None}  # no matplotlib version in the file


def _save(fig, path):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI, metadata=PNG_METADATA)
    plt.close(fig)
    return path


def _finite(values):
    return [v if v is not None and math.isfinite(v) else math.nan for v in values]


def file_name(text):
    """A name for a file: letters, digits, '.', '_' and '-' kept, the rest '_'."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_") or "unnamed"


def grouped_bars(path, title, categories, panels, percent=True):
    """One panel per metric (`panels`: {metric: {series: [one value per category]}}),
    in each one group of bars per category and one bar per series (a run).
    Values are fractions shown as percentages when `percent`; None and NaN leave a gap."""
    runs = max(len(series) for series in panels.values())
    width_in = min(16.0, max(6.0, 0.2 * len(categories) * runs + 2))
    fig, axes = plt.subplots(len(panels), 1, figsize=(width_in, 2.6 * len(panels) + 0.6), squeeze=False, sharex=True)
    width = 0.8 / max(1, runs)
    tilt = len(categories) > 4
    for ax, (metric, series) in zip(axes.flat, panels.items()):
        for k, (name, values) in enumerate(series.items()):
            xs = [i + (k - (len(series) - 1) / 2) * width for i in range(len(categories))]
            ax.bar(xs, [v * 100 if percent else v for v in _finite(values)], width, label=name)
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories, rotation=45 if tilt else 0, ha="right" if tilt else "center", fontsize="small")
        ax.set_ylabel(metric + (" (%)" if percent else ""))
        ax.axhline(0, color="black", linewidth=0.8)
        ax.grid(axis="y", alpha=0.3)
    if runs > 1:
        axes.flat[0].legend(fontsize="small", ncol=runs, loc="lower left", bbox_to_anchor=(0, 1.0))
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def curves(path, title, x, panels, xlabel, percent=True):
    """One panel per metric (`panels`: {metric: {series: [one value per x]}}), one line per series."""
    fig, axes = plt.subplots(1, len(panels), figsize=(4.3 * len(panels), 4), squeeze=False, sharey=True)
    for ax, (metric, series) in zip(axes.flat, panels.items()):
        for name, values in series.items():
            ax.plot(x, [v * 100 if percent else v for v in _finite(values)], marker="o", markersize=3, label=name)
        ax.set_xlabel(xlabel)
        ax.set_title(metric + (" (%)" if percent else ""))
        ax.grid(alpha=0.3)
    axes.flat[-1].legend(fontsize="small")
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def frame_counts(path, title, frames, counts):
    """One panel per count (TP, FP, FN, IDS, ...) against the frame number."""
    fig, axes = plt.subplots(len(counts), 1, figsize=(8, 1.4 * len(counts) + 0.8), sharex=True)
    axes = axes if len(counts) > 1 else [axes]
    for ax, (name, values) in zip(axes, counts.items()):
        ax.step(frames, values, where="mid", linewidth=1)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0, top=max(1, max(values, default=0)) * 1.1)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    axes[0].set_title(title)
    axes[-1].set_xlabel("frame")
    fig.tight_layout()
    return _save(fig, path)


def histograms(path, title, samples, unit="ms", bins=30):
    """One histogram per named list of samples, with its mean and 95th percentile."""
    named = [(name, values) for name, values in samples.items() if values]
    if not named:
        raise ValueError("no samples to plot")
    cols = min(3, len(named))
    rows = (len(named) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
    for ax, (name, values) in zip(axes.flat, named):
        ordered = sorted(values)
        mean = sum(ordered) / len(ordered)
        p95 = ordered[min(len(ordered) - 1, int(math.ceil(0.95 * len(ordered))) - 1)]
        ax.hist(ordered, bins=bins, color="tab:blue", alpha=0.8)
        ax.axvline(mean, color="tab:orange", label=f"mean {mean:.1f} {unit}")
        ax.axvline(p95, color="tab:red", linestyle="--", label=f"95% {p95:.1f} {unit}")
        ax.set_title(f"{name} ({len(ordered)} frames)")
        ax.set_xlabel(f"latency ({unit})")
        ax.set_ylabel("frames")
        ax.legend(fontsize="x-small")
    for ax in list(axes.flat)[len(named):]:
        ax.axis("off")
    fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def load_eval(path):
    with open(path) as f:
        report = json.load(f)
    for key in ("method", "sequences", "combined"):
        if key not in report:
            sys.exit(f"{path}: missing key '{key}' (not an odamot-eval --json file)")
    return report


def plot_eval(json_files, out):
    reports = [load_eval(p) for p in json_files]
    names = []
    for r in reports:  # distinct labels, even for two runs of one method
        label = r["method"]
        while label in names:
            label += "'"
        names.append(label)
    sequences = []
    for r in reports:
        for s in r["sequences"]:
            if s["name"] not in sequences:
                sequences.append(s["name"])
    categories = sequences + ["combined"]
    panels = {}
    for key, label in (("mota", "MOTA"), ("hota", "HOTA"), ("idf1", "IDF1")):
        panels[label] = {}
        for name, r in zip(names, reports):
            by_name = {s["name"]: s["figures"][key] for s in r["sequences"]}
            panels[label][name] = [by_name.get(s) for s in sequences] + [r["combined"]["figures"][key]]
    written = [grouped_bars(out / "sequences.png", "per sequence and combined", categories, panels)]
    alphas = reports[0]["combined"]["hota_per_alpha"]["alpha"]
    panels = {label: {name: r["combined"]["hota_per_alpha"][key] for name, r in zip(names, reports)}
              for key, label in (("hota", "HOTA"), ("det_a", "DetA"), ("ass_a", "AssA"))}
    written.append(curves(out / "hota-alpha.png", "against the localisation threshold alpha (combined)", alphas,
                          panels, "alpha (IoU threshold)"))
    for name, r in zip(names, reports):
        for s in r["sequences"]:
            per_frame = s.get("per_frame")
            if not per_frame:
                continue
            written.append(frame_counts(
                out / f"frames-{file_name(name)}-{file_name(s['name'])}.png", f"{name}, sequence {s['name']}",
                per_frame["frame"], {"TP": per_frame["tp"], "FP": per_frame["fp"], "FN": per_frame["fn"],
                                     "IDS": per_frame["ids"]}))
    return written


def plot_latency(json_file, out, title):
    with open(json_file) as f:
        timing = json.load(f)
    if "stages" not in timing:
        sys.exit(f"{json_file}: missing key 'stages'")
    return [histograms(out / "latency.png", title, timing["stages"], "ms")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    ev = sub.add_parser("eval", help="figures of odamot-eval --json files")
    ev.add_argument("--out", required=True, type=pathlib.Path)
    ev.add_argument("json", nargs="+")
    lat = sub.add_parser("latency", help="per-stage latency histograms")
    lat.add_argument("--out", required=True, type=pathlib.Path)
    lat.add_argument("--title", default="per-stage latency")
    lat.add_argument("json")
    args = ap.parse_args()
    if args.command == "eval":
        written = plot_eval(args.json, args.out)
    else:
        written = plot_latency(args.json, args.out, args.title)
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
