#!/usr/bin/env python3
"""odamot-benchmark's records are the evaluator's figures.

A car detector is trained on a synthetic source-style sequence; the benchmark
runs all four modes on a synthetic target-style KITTI sequence and on the same
frames laid out as a MOTChallenge sequence (given as a folder of sequences),
with --max-frames. For every record of benchmark.json, `odamot-eval` is run
here on the record's result file and ground truth, and its JSON must equal the
record's "evaluation"; the Markdown table (benchmark.md, and stdout) must show
the same MOTA, IDF1, HOTA, IDS; --plot must write one run file per mode and
rules with the records' counts, and the figures. Unknown options and bad
values must exit 2.
"""
import argparse
import json
import pathlib
import shutil
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support" / "python"))
from synthetic_runs import mot_layout, run, synthetic_car_detector  # noqa: E402

MODES = ["odamot", "cit", "cft", "sort"]


def percent(value):
    """A ratio as odamot-eval prints it: a percentage with 2 decimals, n/a when undefined (JSON null)."""
    return "n/a" if value is None else f"{100 * value:.2f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, type=pathlib.Path)
    ap.add_argument("--config-dir", required=True, type=pathlib.Path)
    ap.add_argument("--work", required=True, type=pathlib.Path)
    args = ap.parse_args()
    if args.work.exists():
        shutil.rmtree(args.work)
    args.work.mkdir(parents=True)
    bench = args.bin / "odamot-benchmark"

    # Strict options: each mistake exits 2 before anything runs.
    for bad in (["--no-such-option"], ["--modes", "odamot,kalman"], ["--max-frames", "ten"], ["--max-frames", "0"],
                ["--config"], ["stray"], ["--config", "a/fast.yaml", "--config", "b/fast.yaml"]):
        run([bench, *bad], expect=2)
    run([bench, "--help"])

    model = synthetic_car_detector(args.bin, args.work, target_frames=14)
    kitti = args.work / "target" / "image_02" / "0008"
    mot_root = args.work / "mot"
    mot_layout(kitti, args.work / "target" / "label_02" / "0008.txt", mot_root / "SYN-08")
    # A sequence without ground truth is refused before any run.
    no_gt = args.work / "no_gt" / "SYN-09"
    (no_gt / "img1").mkdir(parents=True)
    shutil.copy(next(kitti.glob("*.png")), no_gt / "img1" / "000001.png")
    refused = run([bench, "--config", args.config_dir / "fast.yaml", "--sequences", no_gt], expect=1)
    if "gt.txt" not in refused.stderr:
        sys.exit(f"FAIL: the error does not name the missing gt/gt.txt: {refused.stderr}")

    max_frames = 10
    out = args.work / "bench"
    result = run([bench, "--config", args.config_dir / "fast.yaml", "--set", f"detector.model={model}", "--set",
                  "detector.category=car", "--sequences", kitti, "--sequences", mot_root, "--out", out,
                  "--max-frames", max_frames, "--plot", out / "plots"])
    table = (out / "benchmark.md").read_text()
    if result.stdout != table:
        sys.exit("FAIL: stdout is not the table of benchmark.md")
    if "frame 10/10" not in result.stderr:
        sys.exit(f"FAIL: no progress on stderr:\n{result.stderr}")
    records = json.loads((out / "benchmark.json").read_text())["records"]
    expected = [(s, m) for s in ("0008", "SYN-08") for m in MODES]
    got = [(r["sequence"], r["mode"]) for r in records]
    if got != expected:
        sys.exit(f"FAIL: records {got}, expected {expected}")
    rows = [line.split("|")[1:-1] for line in table.splitlines()[2:]]
    if len(rows) != len(records):
        sys.exit(f"FAIL: {len(rows)} table rows for {len(records)} records")
    found = 0
    for record, row in zip(records, rows):
        label = f"{record['sequence']} {record['mode']}"
        eval_json = args.work / f"eval-{record['sequence']}-{record['mode']}.json"
        run([args.bin / "odamot-eval", "--gt", record["ground_truth"], "--results", record["results"], "--class",
             "car", "--name", record["mode"], "--max-frames", max_frames, "--json", eval_json])
        evaluated = json.loads(eval_json.read_text())
        if record["evaluation"] != evaluated:
            sys.exit(f"FAIL: {label}: the record's evaluation differs from odamot-eval's {eval_json}")
        rules = "kitti" if record["sequence"] == "0008" else "mot15"
        if record["rules"] != rules or evaluated["convention"] != rules:
            sys.exit(f"FAIL: {label}: rules {record['rules']}, expected {rules}")
        figures, counts = evaluated["combined"]["figures"], evaluated["combined"]["counts"]
        if counts["frames"] != max_frames or record["frames"] != max_frames:
            sys.exit(f"FAIL: {label}: {record['frames']} frames run, {counts['frames']} scored, expected {max_frames}")
        cells = [c.strip() for c in row]
        want = [record["profile"], record["sequence"], rules, record["mode"],
                *[percent(figures[k]) for k in ("mota", "motp", "idf1", "hota", "recall", "precision")],
                f"{counts['ids']:.0f}", f"{counts['frag']:.0f}", f"{record['frames_per_second']:.2f}"]
        if cells != want:
            sys.exit(f"FAIL: {label}: table row {cells}, expected {want}")
        if record["profile"] != "fast" or not record["frames_per_second"] > 0:
            sys.exit(f"FAIL: {label}: profile {record['profile']}, {record['frames_per_second']} frames/s")
        found += counts["tp"] + counts["fp"]
        print(f"{label}: MOTA {percent(figures['mota'])} %, {counts['tp']} TP, {counts['fp']} FP; "
              f"record = odamot-eval's JSON")
    if found == 0:
        sys.exit("FAIL: no run output a box; the comparison would not exercise the figures")

    # --plot: one run per profile, mode and rules, drawn by odamot-eval --plot's script.
    plots = out / "plots"
    for record in records:
        run_json = plots / f"fast-{record['mode']}-{record['rules']}.json"
        if not run_json.is_file():
            sys.exit(f"FAIL: --plot wrote no {run_json}")
        drawn = json.loads(run_json.read_text())
        if drawn["combined"]["counts"] != record["evaluation"]["combined"]["counts"]:
            sys.exit(f"FAIL: {run_json}: its counts differ from the record's")
    frame_figures = sorted(plots.glob("frames-*.png"))
    if len(frame_figures) != len(records):
        sys.exit(f"FAIL: --plot drew {len(frame_figures)} per-frame figures for {len(records)} records")
    for figure in ("sequences.png", "hota-alpha.png"):
        if not (plots / figure).stat().st_size > 0:
            sys.exit(f"FAIL: --plot drew no {figure}")
    print(f"--plot: {len(frame_figures) + 2} figures in {plots}")


if __name__ == "__main__":
    main()
