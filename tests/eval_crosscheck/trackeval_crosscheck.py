"""Scores the same inputs with odamot-eval and with TrackEval's own dataset
classes and metrics, and fails when a figure or count differs by more than the
tolerance. Every input is laid out in a temporary folder as TrackEval expects.

  synthetic   MOT17- and MOT20-style sequences generated here from a seed, with
              every MOTChallenge class (pedestrians, zero-marked pedestrians,
              the distractors 2, 7, 8, 12, non_mot_vehicle 6 and the other
              classes), through MotChallenge2DBox with BENCHMARK MOT17 and MOT20.
              Needs nothing from ../shared.
  shared      TUD-Campus through MotChallenge2DBox MOT15 (as published) and as a
              MOT17-style file (its rows given classes and marks from a seed);
              the KITTI tracker outputs through Kitti2DBox (class car, the
              devkit seqmap). Exits 77 (skipped) when SHARED_DIR lacks the data.

usage: trackeval_crosscheck.py synthetic ODAMOT_EVAL
       trackeval_crosscheck.py shared ODAMOT_EVAL SHARED_DIR SEQMAP [TRACKER ...]
"""

import json
import os
import random
import subprocess
import sys
import tempfile
import warnings

SKIP = 77
TOLERANCE = 1e-4
# odamot-eval JSON key -> (TrackEval metric, field)
COMPARED = {"hota": ("HOTA", "HOTA"), "det_a": ("HOTA", "DetA"), "ass_a": ("HOTA", "AssA"),
            "idf1": ("Identity", "IDF1"), "idtp": ("Identity", "IDTP")}
# Also compared in MOT mode, where our CLEAR MOT is TrackEval's.
COMPARED_MOT = {"mota": ("CLEAR", "MOTA"), "motp": ("CLEAR", "MOTP"), "ids": ("CLEAR", "IDSW"),
                "frag": ("CLEAR", "Frag"), "tp": ("CLEAR", "CLR_TP"), "fp": ("CLEAR", "CLR_FP"),
                "fn": ("CLEAR", "CLR_FN"), "mostly_tracked": ("CLEAR", "MT"), "mostly_lost": ("CLEAR", "ML")}

# MOTChallenge 16+ classes (TrackEval's class_name_to_class_id).
PEDESTRIAN, NON_MOT_VEHICLE = 1, 6
DISTRACTORS = [2, 7, 8, 12]  # person_on_vehicle, static_person, distractor, reflection
OTHERS = [3, 4, 5, 9, 10, 11, 13]


def odamot_scores(binary, args, workdir, name, convention):
    out = os.path.join(workdir, name + ".json")
    subprocess.run([binary, *args, "--json", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        report = json.load(f)
    if report["convention"] != convention:
        raise RuntimeError(f"{name}: odamot-eval chose convention {report['convention']}, expected {convention}")
    combined = report["combined"]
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
        print(f"{label:24s} {key:14s} odamot {ours[key]:14.8f}  TrackEval {theirs[field]:14.8f}  "
              f"delta {delta:.2e}{'' if ok else '  FAIL'}")
    return failed, worst


def link(src, dst):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    os.symlink(src, dst)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def mot_dataset(work, benchmark, seq_info):
    import trackeval
    return trackeval.datasets.MotChallenge2DBox({
        "GT_FOLDER": os.path.join(work, "gt"), "TRACKERS_FOLDER": os.path.join(work, "trackers"),
        "BENCHMARK": benchmark, "SEQ_INFO": seq_info, "SKIP_SPLIT_FOL": True, "TRACKERS_TO_EVAL": ["test"],
        "PRINT_CONFIG": False})


# ---- the synthetic MOT17-style case ------------------------------------------------------------


def synthetic_sequence(seed, frames=80, width=1920, height=1080):
    """Ground truth rows (frame, id, x, y, w, h, consider, class, visibility) and a
    tracker's rows (frame, id, x, y, w, h, conf) on it, both from `seed`."""
    rng = random.Random(seed)
    kinds = ([(PEDESTRIAN, 1)] * 14 + [(PEDESTRIAN, 0)] * 3 + [(c, 0) for c in DISTRACTORS] * 2 +
             [(12, 1), (NON_MOT_VEHICLE, 0), (NON_MOT_VEHICLE, 0)] + [(c, 0) for c in OTHERS] + [(3, 1)])
    objects = []
    for oid, (cls, consider) in enumerate(kinds, start=1):
        w = rng.uniform(40, 110)
        start = rng.randrange(0, frames // 2)
        end = rng.randrange(start + frames // 4, frames + 1)
        if cls != PEDESTRIAN and rng.random() < 0.6 and objects:
            # Next to a pedestrian, so that one tracker box may overlap both.
            lead = rng.choice([o for o in objects if o["cls"] == PEDESTRIAN])
            x, y, vx, vy = lead["x"] + rng.uniform(0.2, 0.5) * w, lead["y"], lead["vx"], lead["vy"]
            start, end = lead["start"], lead["end"]
        else:
            x, y = rng.uniform(0, width - w), rng.uniform(0, height - 2.5 * w)
            vx, vy = rng.uniform(-6, 6), rng.uniform(-1, 1)
        objects.append({"id": oid, "cls": cls, "consider": consider, "w": w, "h": 2.5 * w, "x": x, "y": y,
                        "vx": vx, "vy": vy, "start": start, "end": end})
    gt, tracker = [], []
    next_track = 100
    track_of = {}
    for t in range(frames):
        used = set()
        for o in objects:
            if not o["start"] <= t < o["end"]:
                continue
            x, y = o["x"] + o["vx"] * (t - o["start"]), o["y"] + o["vy"] * (t - o["start"])
            gt.append((t + 1, o["id"], x, y, o["w"], o["h"], o["consider"], o["cls"], rng.uniform(0.1, 1.0)))
            if rng.random() > (0.85 if o["cls"] == PEDESTRIAN else 0.7):
                continue  # missed
            if o["id"] not in track_of or rng.random() < 0.04:
                track_of[o["id"]] = next_track  # a new track: an id switch or a fragment
                next_track += 1
            tid = track_of[o["id"]]
            if tid in used:
                continue
            used.add(tid)
            sigma = 0.08 if rng.random() < 0.85 else 0.35  # most boxes overlap well, some below IoU 0.5
            tracker.append((t + 1, tid, x + rng.gauss(0, sigma) * o["w"], y + rng.gauss(0, sigma) * o["h"],
                            o["w"] * (1 + rng.gauss(0, sigma / 2)), o["h"] * (1 + rng.gauss(0, sigma / 2)),
                            rng.uniform(0.3, 1)))
        for _ in range(rng.choice([0, 0, 1, 2])):  # false positives
            w = rng.uniform(40, 110)
            tracker.append((t + 1, next_track, rng.uniform(0, width - w), rng.uniform(0, height - 2.5 * w), w,
                            2.5 * w, rng.uniform(0.3, 1)))
            next_track += 1
    return gt, tracker


def matched_classes(gt, tracker):
    """How many tracker boxes TrackEval's preprocessing matches to each (class,
    consider) kind of ground truth: the proof that the case exercises every rule."""
    import numpy as np
    from scipy.optimize import linear_sum_assignment
    from trackeval.datasets._base_dataset import _BaseDataset
    counts = {}
    for t in sorted({r[0] for r in gt}):
        g = [r for r in gt if r[0] == t]
        d = [r for r in tracker if r[0] == t]
        if not g or not d:
            continue
        iou = _BaseDataset._calculate_box_ious(np.array([r[2:6] for r in g]), np.array([r[2:6] for r in d]))
        iou[iou < 0.5 - np.finfo("float").eps] = 0
        rows, cols = linear_sum_assignment(-iou)
        for r, c in zip(rows, cols):
            if iou[r, c] > np.finfo("float").eps:
                key = (g[r][7], g[r][6])
                counts[key] = counts.get(key, 0) + 1
    return counts


def write_synthetic(work, name, seed):
    gt, tracker = synthetic_sequence(seed)
    frames = max(r[0] for r in gt)
    write(os.path.join(work, "gt", name, "gt", "gt.txt"),
          "".join(f"{f},{i},{x:.3f},{y:.3f},{w:.3f},{h:.3f},{c},{k},{v:.2f}\n" for f, i, x, y, w, h, c, k, v in gt))
    write(os.path.join(work, "gt", name, "seqinfo.ini"),
          f"[Sequence]\nname={name}\nimDir=img1\nframeRate=30\nseqLength={frames}\nimWidth=1920\n"
          "imHeight=1080\nimExt=.jpg\n")
    write(os.path.join(work, "trackers", "test", "data", name + ".txt"),
          "".join(f"{f},{i},{x:.3f},{y:.3f},{w:.3f},{h:.3f},{s:.4f},-1,-1,-1\n" for f, i, x, y, w, h, s in tracker))
    return gt, tracker


def run_synthetic(binary):
    failed = False
    worst = 0.0
    with tempfile.TemporaryDirectory() as root:
        cases = [("MOT17-90-SYN", 17, "MOT17", [], "mot16"),
                 ("MOT17-90-SYN", 17, "MOT20", ["--convention", "mot20"], "mot20"),
                 ("MOT20-90-SYN", 20, "MOT20", [], "mot20")]
        for name, seed, benchmark, extra, convention in cases:
            work = os.path.join(root, benchmark + "-" + name)
            gt, tracker = write_synthetic(work, name, seed)
            counts = matched_classes(gt, tracker)
            needed = [(c, 0) for c in DISTRACTORS] + [(12, 1), (PEDESTRIAN, 0), (PEDESTRIAN, 1),
                                                      (NON_MOT_VEHICLE, 0), (3, 1)]
            missing = [k for k in needed if counts.get(k, 0) == 0]
            if missing:
                raise RuntimeError(f"seed {seed}: no tracker box matched to (class, consider) {missing}; "
                                   "the case does not exercise every rule")
            print(f"{name} seed {seed}: {len(gt)} gt rows, {len(tracker)} tracker rows; matched per "
                  f"(class, consider): {dict(sorted(counts.items()))}")
            theirs = trackeval_scores(mot_dataset(work, benchmark, {name: None}), ["HOTA", "CLEAR", "Identity"])
            ours = odamot_scores(binary, ["--gt", os.path.join(work, "gt"),
                                          "--results", os.path.join(work, "trackers", "test", "data"), *extra],
                                 work, name, convention)
            f, w = compare(f"{name} {benchmark}", ours, theirs["test"], {**COMPARED, **COMPARED_MOT})
            failed |= f
            worst = max(worst, w)
    return failed, worst


# ---- real data from ../shared ------------------------------------------------------------------


def tud_as_mot17(gt_path, seed):
    """TUD-Campus's ground truth as MOT16+ rows: each row a class and a mark from `seed`."""
    rng = random.Random(seed)
    kinds = [(PEDESTRIAN, 1)] * 70 + [(PEDESTRIAN, 0)] * 5 + [(c, 0) for c in DISTRACTORS] * 4 + \
            [(NON_MOT_VEHICLE, 0), (NON_MOT_VEHICLE, 0), (3, 1), (9, 0), (12, 1)]
    out = []
    with open(gt_path) as f:
        for line in f:
            if not line.strip():
                continue
            fields = line.strip().split(",")
            cls, consider = rng.choice(kinds)
            out.append(",".join(fields[:6] + [str(consider), str(cls), f"{rng.uniform(0.1, 1):.2f}"]) + "\n")
    return "".join(out)


def run_shared(binary, shared, seqmap, trackers):
    tud = os.path.join(shared, "reference", "motmetrics_tud_campus")
    labels = os.path.join(shared, "data", "kitti_tracking", "training", "label_02")
    outputs = os.path.join(shared, "data", "kitti_tracker_outputs")
    missing = [p for p in [tud, labels] + [os.path.join(outputs, t) for t in trackers] if not os.path.isdir(p)]
    if missing:
        print("shared data not found: " + ", ".join(missing) + " (skipped)")
        return None
    import trackeval

    failed = False
    worst = 0.0
    with open(os.path.join(tud, "gt.txt")) as f:
        tud_length = max(int(line.split(",")[0]) for line in f if line.strip())
    with tempfile.TemporaryDirectory() as work:
        # TUD-Campus, MOT15 convention, as published.
        mot = os.path.join(work, "mot15")
        link(os.path.join(tud, "gt.txt"), os.path.join(mot, "gt", "TUD-Campus", "gt", "gt.txt"))
        link(os.path.join(tud, "test.txt"), os.path.join(mot, "trackers", "test", "data", "TUD-Campus.txt"))
        theirs = trackeval_scores(mot_dataset(mot, "MOT15", {"TUD-Campus": tud_length}), ["HOTA", "CLEAR", "Identity"])
        ours = odamot_scores(binary, ["--gt", os.path.join(tud, "gt.txt"), "--results", os.path.join(tud, "test.txt")],
                             work, "tud", "mot15")
        f, w = compare("TUD-Campus MOT15", ours, theirs["test"], {**COMPARED, **COMPARED_MOT})
        failed |= f
        worst = max(worst, w)

        # TUD-Campus as a MOT17 sequence: the real tracker output against distractors and marks.
        mot = os.path.join(work, "mot17")
        write(os.path.join(mot, "gt", "TUD-Campus", "gt", "gt.txt"), tud_as_mot17(os.path.join(tud, "gt.txt"), 16))
        link(os.path.join(tud, "test.txt"), os.path.join(mot, "trackers", "test", "data", "TUD-Campus.txt"))
        theirs = trackeval_scores(mot_dataset(mot, "MOT17", {"TUD-Campus": tud_length}), ["HOTA", "CLEAR", "Identity"])
        ours = odamot_scores(binary, ["--gt", os.path.join(mot, "gt"),
                                      "--results", os.path.join(mot, "trackers", "test", "data")],
                             work, "tud17", "mot16")
        f, w = compare("TUD-Campus as MOT17", ours, theirs["test"], {**COMPARED, **COMPARED_MOT})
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
                                          "--seqmap", seqmap], work, t, "kitti")
            f, w = compare("KITTI " + t, ours, all_theirs[t], COMPARED)
            failed |= f
            worst = max(worst, w)
    return failed, worst


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("synthetic", "shared") or (sys.argv[1] == "shared" and
                                                                            len(sys.argv) < 5):
        print(__doc__)
        return 2
    warnings.filterwarnings("ignore")
    binary = sys.argv[2]
    if sys.argv[1] == "synthetic":
        outcome = run_synthetic(binary)
    else:
        outcome = run_shared(binary, sys.argv[3], sys.argv[4], sys.argv[5:] or ["CIWT", "YOLO-SORT", "YOLOX-OC-SORT"])
        if outcome is None:
            return SKIP
    failed, worst = outcome
    print(f"largest delta {worst:.2e} (tolerance {TOLERANCE:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
