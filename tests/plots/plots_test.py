"""odamot-eval --plot and odamot-log-results --timing --plot on inputs made
here: every figure is written as a PNG of the expected size, the same input
gives the same bytes, stdout keeps only the tool's table, and the latencies in
latency.json are the ones the log's receive times give.

usage: plots_test.py BIN_DIR
"""
import json
import os
import pathlib
import random
import struct
import subprocess
import sys
import tempfile

import lcm
from odamot import features_t, flow_t, header_t, image_t, model_set_t, sample_set_t, track_list_t

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)


def png_size(path):
    data = pathlib.Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", data[16:24])


def run(cmd):
    result = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"command failed ({result.returncode}): {' '.join(map(str, cmd))}\n{result.stderr}")
    return result.stdout


def write_mot(work, seed):
    """Two MOT17-style sequences and two trackers' results on them."""
    rng = random.Random(seed)
    for seq in ("SEQ-A", "SEQ-B"):
        gt, results = [], {"good": [], "poor": []}
        for f in range(1, 31):
            for pid in range(1, 4):
                x, y = 100 * pid + 3 * f, 50
                gt.append(f"{f},{pid},{x},{y},40,100,1,1,1\n")
                for name, p in (("good", 0.9), ("poor", 0.6)):
                    if rng.random() < p:
                        tid = pid if name == "good" or f < 15 else pid + 10
                        results[name].append(f"{f},{tid},{x + rng.uniform(-4, 4):.2f},{y},40,100,0.9,-1,-1,-1\n")
        (work / "gt" / seq / "gt").mkdir(parents=True)
        (work / "gt" / seq / "gt" / "gt.txt").write_text("".join(gt))
        for name, rows in results.items():
            (work / name).mkdir(exist_ok=True)
            (work / name / f"{seq}.txt").write_text("".join(rows))


def test_eval(bin_dir, work):
    write_mot(work, 5)
    eval_bin = bin_dir / "odamot-eval"
    for name in ("good", "poor"):
        run([eval_bin, "--gt", work / "gt", "--results", work / name, "--json", work / f"{name}.json"])
    figures = work / "figures"
    table = run([eval_bin, "--compare", work / "good.json", work / "poor.json", "--plot", figures])
    lines = table.splitlines()
    check(len(lines) == 4 and lines[2].startswith("good") and lines[3].startswith("poor"),
          f"--compare --plot: stdout is not only the table:\n{table}")
    expected = {"sequences.png": None, "hota-alpha.png": None}
    for run_name in ("good", "poor"):
        for seq in ("SEQ-A", "SEQ-B"):
            expected[f"frames-{run_name}-{seq}.png"] = None
    written = sorted(p.name for p in figures.iterdir())
    check(written == sorted(expected), f"figures written: {written}, expected {sorted(expected)}")
    for name in written:
        size = png_size(figures / name)
        check(size is not None and size[0] >= 400 and size[1] >= 300, f"{name}: not a PNG of a useful size: {size}")
    # The same input gives the same bytes.
    again = work / "figures-again"
    run([eval_bin, "--compare", work / "good.json", work / "poor.json", "--plot", again])
    for name in written:
        check((figures / name).read_bytes() == (again / name).read_bytes(), f"{name} differs between two runs")
    # One run with --plot and no --json: its JSON goes beside the figures.
    single = work / "single"
    out = run([eval_bin, "--gt", work / "gt", "--results", work / "good", "--name", "only one", "--plot", single])
    check(out.splitlines()[-1].startswith("only one"), f"--plot: stdout is not the table:\n{out}")
    check((single / "only_one.json").is_file(), "--plot without --json did not write DIR/only_one.json")
    check((single / "frames-only_one-SEQ-B.png").is_file(), "--plot did not draw frames-only_one-SEQ-B.png")
    print(f"odamot-eval --plot: {len(written)} figures, identical twice; stdout is the table")


def message(cls, frame):
    msg = cls()
    msg.header = header_t()
    msg.header.sequence = "plots"
    msg.header.frame = frame
    msg.header.utime = frame * 100000
    return msg


def test_latency(bin_dir, work):
    """A log whose receive times give known latencies per stage."""
    log_path = work / "run.lcmlog"
    log = lcm.EventLog(str(log_path), "w", overwrite=True)
    expected = {"features": [], "flow": [], "tracker": [], "learner": [], "end-to-end": []}
    events = []
    models_prev = None
    for t in range(12):
        image = t * 100000
        features = image + 30000 + 1000 * t
        flow = image + 20000
        tracks = max(features, flow, models_prev if models_prev is not None else 0) + 5000
        samples = tracks + 1000
        models = max(features, samples) + 3000
        events += [(image, "IMAGE", image_t, t), (features, "FEATURES", features_t, t), (flow, "FLOW", flow_t, t),
                   (tracks, "TRACKS", track_list_t, t), (samples, "SAMPLES", sample_set_t, t),
                   (models, "MODELS", model_set_t, t)]
        expected["features"].append((features - image) / 1e3)
        expected["flow"].append((flow - image) / 1e3)
        ready = max(features, flow) if models_prev is None else max(features, flow, models_prev)  # MODELS(t-1)
        expected["tracker"].append((tracks - ready) / 1e3)
        expected["learner"].append((models - max(features, samples)) / 1e3)
        expected["end-to-end"].append((models - image) / 1e3)
        models_prev = models
    for utime, channel, cls, frame in sorted(events, key=lambda e: e[0]):  # lcm-logger writes in receive order
        log.write_event(utime, channel, message(cls, frame).encode())
    log.close()
    plot_dir = work / "latency"
    out = run([bin_dir / "odamot-log-results", "--log", log_path, "--timing", "--plot", plot_dir])
    check("stage" in out and "latency.png" not in out, f"--timing --plot: stdout is not only the timing table:\n{out}")
    with open(plot_dir / "latency.json") as f:
        stages = json.load(f)["stages"]
    for stage, values in expected.items():
        got = stages.get(stage)
        check(got is not None and len(got) == len(values) and all(abs(a - b) < 1e-3 for a, b in zip(got, values)),
              f"latency of {stage}: {got}, expected {values}")
    size = png_size(plot_dir / "latency.png")
    check(size is not None and size[0] >= 600, f"latency.png: not a PNG of a useful size: {size}")
    print(f"odamot-log-results --timing --plot: latencies of {len(expected)} stages as logged; latency.png {size}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    bin_dir = pathlib.Path(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        (work / "eval").mkdir()
        (work / "log").mkdir()
        test_eval(bin_dir, work / "eval")
        test_latency(bin_dir, work / "log")
    print(f"{'FAILED' if FAILURES else 'passed'}: {len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    os.environ.setdefault("MPLBACKEND", "Agg")
    sys.exit(main())
