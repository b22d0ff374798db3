"""Scores the same inputs with odamot-eval and with TrackEval's own dataset
classes and metrics, and fails when HOTA, DetA, AssA or IDF1 differ by more
than the tolerance. TUD-Campus runs through MotChallenge2DBox (MOT15), the
KITTI tracker outputs through Kitti2DBox (class car, the devkit seqmap), each
from a temporary folder laid out as TrackEval expects.

usage: trackeval_crosscheck.py ODAMOT_EVAL SHARED_DIR SEQMAP [TRACKER ...]
Exits 77 (skipped) when SHARED_DIR lacks the data.
"""

import json
import os
import subprocess
import sys
import tempfile
import warnings

SKIP = 77
TOLERANCE = 1e-4
# odamot-eval JSON key -> (TrackEval metric, field)
COMPARED = {"hota": ("HOTA", "HOTA"), "det_a": ("HOTA", "DetA"), "ass_a": ("HOTA", "AssA"),
            "idf1": ("Identity", "IDF1")}
# Also compared in MOT mode, where our CLEAR MOT is TrackEval's.
COMPARED_MOT = {"mota": ("CLEAR", "MOTA"), "motp": ("CLEAR", "MOTP"), "ids": ("CLEAR", "IDSW"),
                "frag": ("CLEAR", "Frag")}


def odamot_scores(binary, args, workdir, name):
    out = os.path.join(workdir, name + ".json")
    subprocess.run([binary, *args, "--json", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        combined = json.load(f)["combined"]
    return {**combined["figures"], **combined["counts"]}


def trackeval_scores(dataset, metric_names):
    import numpy as np
    import trackeval
    metrics = {"HOTA": trackeval.metrics.HOTA(), "CLEAR": trackeval.metrics.CLEAR({"PRINT_CONFIG": False}),
               "Identity": trackeval.metrics.Identity({"PRINT_CONFIG": False})}
    evaluator = trackeval.Evaluator({"USE_PARALLEL": False, "PRINT_RESULTS": False, "PRINT_CONFIG": False,
                                     "TIME_PROGRESS": False, "OUTPUT_SUMMARY": False, "OUTPUT_DETAILED": False,
                                     "PLOT_CURVES": False, "DISPLAY_LESS_PROGRESS": True})
    results, messages = evaluator.evaluate([dataset], [metrics[m] for m in metric_names])
    per_tracker = next(iter(results.values()))
    out = {}
    for tracker, by_seq in per_tracker.items():
        if not isinstance(by_seq, dict):
            raise RuntimeError(f"TrackEval failed for {tracker}: {messages}")
        cls_res = next(iter(by_seq["COMBINED_SEQ"].values()))
        out[tracker] = {(m, f): float(np.mean(v)) for m, fields in cls_res.items() for f, v in fields.items()
                        if np.size(v) > 0}
    return out


def compare(label, ours, theirs, keys):
    worst = 0.0
    failed = False
    for key, field in keys.items():
        delta = abs(ours[key] - theirs[field])
        worst = max(worst, delta)
        ok = delta <= TOLERANCE
        failed |= not ok
        print(f"{label:20s} {key:6s} odamot {ours[key]:.8f}  TrackEval {theirs[field]:.8f}  "
              f"delta {delta:.2e}{'' if ok else '  FAIL'}")
    return failed, worst


def link(src, dst):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    os.symlink(src, dst)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    binary, shared, seqmap = sys.argv[1:4]
    trackers = sys.argv[4:] or ["CIWT", "YOLO-SORT", "YOLOX-OC-SORT"]
    tud = os.path.join(shared, "reference", "motmetrics_tud_campus")
    labels = os.path.join(shared, "data", "kitti_tracking", "training", "label_02")
    outputs = os.path.join(shared, "data", "kitti_tracker_outputs")
    missing = [p for p in [tud, labels] + [os.path.join(outputs, t) for t in trackers] if not os.path.isdir(p)]
    if missing:
        print("shared data not found: " + ", ".join(missing) + " (skipped)")
        return SKIP
    warnings.filterwarnings("ignore")
    import trackeval

    failed = False
    worst = 0.0
    with tempfile.TemporaryDirectory() as work:
        # TUD-Campus, MOTChallenge (MOT15) convention.
        link(os.path.join(tud, "gt.txt"), os.path.join(work, "mot", "gt", "TUD-Campus", "gt", "gt.txt"))
        link(os.path.join(tud, "test.txt"), os.path.join(work, "mot", "trackers", "test", "data", "TUD-Campus.txt"))
        with open(os.path.join(tud, "gt.txt")) as f:
            length = max(int(line.split(",")[0]) for line in f if line.strip())
        dataset = trackeval.datasets.MotChallenge2DBox({
            "GT_FOLDER": os.path.join(work, "mot", "gt"), "TRACKERS_FOLDER": os.path.join(work, "mot", "trackers"),
            "BENCHMARK": "MOT15", "SEQ_INFO": {"TUD-Campus": length}, "SKIP_SPLIT_FOL": True,
            "TRACKERS_TO_EVAL": ["test"], "PRINT_CONFIG": False})
        theirs = trackeval_scores(dataset, ["HOTA", "CLEAR", "Identity"])["test"]
        ours = odamot_scores(binary, ["--gt", os.path.join(tud, "gt.txt"), "--results", os.path.join(tud, "test.txt")],
                             work, "tud")
        f, w = compare("TUD-Campus", ours, theirs, {**COMPARED, **COMPARED_MOT})
        failed |= f
        worst = max(worst, w)

        # KITTI training, class car: TrackEval's Kitti2DBox on the devkit seqmap.
        kitti = os.path.join(work, "kitti")
        with open(seqmap) as f:
            sequences = [line.split()[0] for line in f if line.strip()]
        for seq in sequences:
            link(os.path.join(labels, seq + ".txt"), os.path.join(kitti, "gt", "label_02", seq + ".txt"))
            for t in trackers:
                link(os.path.join(outputs, t, seq + ".txt"), os.path.join(kitti, "trackers", t, "data", seq + ".txt"))
        link(os.path.abspath(seqmap), os.path.join(kitti, "gt", "evaluate_tracking.seqmap.training"))
        dataset = trackeval.datasets.Kitti2DBox({
            "GT_FOLDER": os.path.join(kitti, "gt"), "TRACKERS_FOLDER": os.path.join(kitti, "trackers"),
            "CLASSES_TO_EVAL": ["car"], "TRACKERS_TO_EVAL": trackers, "PRINT_CONFIG": False})
        all_theirs = trackeval_scores(dataset, ["HOTA", "Identity"])
        for t in trackers:
            ours = odamot_scores(binary, ["--gt", labels, "--results", os.path.join(outputs, t), "--class", "car",
                                          "--seqmap", seqmap], work, t)
            f, w = compare("KITTI " + t, ours, all_theirs[t], COMPARED)
            failed |= f
            worst = max(worst, w)
    print(f"largest delta {worst:.2e} (tolerance {TOLERANCE:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
