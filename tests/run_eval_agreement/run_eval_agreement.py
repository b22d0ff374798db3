#!/usr/bin/env python3
"""odamot-run scores itself as odamot-eval scores the same files.

For each source, `odamot-run` (which writes <out>/<seq>.txt and <out>/<seq>.json)
and then `odamot-eval --gt <the ground truth next to the source> --results
<out>/<seq>.txt --json ...` with the same class, name and --max-frames; the two
JSON files must be byte-identical. Sources: a synthetic KITTI sequence, the
same frames laid out as a MOTChallenge sequence (1-based frames, seqinfo.ini),
and TUD-Campus from ../shared when present (skipped with a message otherwise).
Each is run whole and with --max-frames.
"""
import argparse
import json
import pathlib
import shutil
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support" / "python"))
from synthetic_runs import mot_layout, run, synthetic_car_detector  # noqa: E402


def check(args, label, source, gt, sequence, category, run_args, max_frames):
    out = args.work / "runs" / f"{label}-{max_frames or 'all'}"
    limit = ["--max-frames", str(max_frames)] if max_frames else []
    run([args.bin / "odamot-run", "--source", source, "--out", out, *run_args, *limit])
    run_json = out / f"{sequence}.json"
    eval_json = out / f"{sequence}.eval.json"
    run([args.bin / "odamot-eval", "--gt", gt, "--results", out / f"{sequence}.txt", "--class", category,
         "--name", "odamot", "--json", eval_json, *limit])
    a, b = run_json.read_bytes(), eval_json.read_bytes()
    if a != b:
        sys.exit(f"FAIL: {label}, max frames {max_frames or 'all'}: {run_json} and {eval_json} differ")
    counts = json.loads(a)["combined"]["counts"]
    frames, gt_boxes, found = counts["frames"], counts["gt"], counts["tp"] + counts["fp"]
    print(f"{label}, max frames {max_frames or 'all'}: identical JSON ({frames} frames, {gt_boxes} ground-truth "
          f"boxes, {found} matched or false results)")
    return counts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, type=pathlib.Path)
    ap.add_argument("--config-dir", required=True, type=pathlib.Path)
    ap.add_argument("--shared", required=True, type=pathlib.Path)
    ap.add_argument("--work", required=True, type=pathlib.Path)
    args = ap.parse_args()
    if args.work.exists():
        shutil.rmtree(args.work)
    args.work.mkdir(parents=True)

    # A car detector that fires on the synthetic sequence (as tests/run_determinism does).
    model = synthetic_car_detector(args.bin, args.work, target_frames=25)
    car = ["--config", args.config_dir / "fast.yaml", "--mode", "odamot", "--set", f"detector.model={model}",
           "--set", "detector.category=car"]
    kitti_images = args.work / "target" / "image_02" / "0008"
    kitti_labels = args.work / "target" / "label_02" / "0008.txt"
    mot = args.work / "mot" / "SYN-08"
    mot_gt = mot_layout(kitti_images, kitti_labels, mot)

    for max_frames in (None, 9):
        kitti = check(args, "synthetic KITTI", kitti_images, kitti_labels, "0008", "car", car, max_frames)
        motc = check(args, "synthetic MOT", mot, mot_gt, "SYN-08", "car", car, max_frames)
        expected_frames = max_frames or 25
        if kitti["frames"] != expected_frames or motc["frames"] != expected_frames:
            sys.exit(f"FAIL: scored {kitti['frames']} (KITTI) and {motc['frames']} (MOT) frames, "
                     f"expected {expected_frames}")
        if kitti["tp"] + kitti["fp"] == 0:
            sys.exit("FAIL: the tracker output nothing; the comparison would not exercise the results")
        # The same frames and boxes in both layouts: the MOT path must not lose the first frame.
        if motc["gt"] < kitti["gt"]:
            sys.exit(f"FAIL: the MOT layout scores {motc['gt']} ground-truth boxes, the KITTI one {kitti['gt']}")

    tud = args.shared / "data" / "mot15" / "TUD-Campus"
    if not tud.exists():
        print(f"skipped TUD-Campus: {tud} not found")
        return
    pedestrians = ["--config", args.config_dir / "pedestrian-inria.yaml", "--mode", "odamot"]
    for max_frames in (None, 12):
        counts = check(args, "TUD-Campus", tud, tud / "gt" / "gt.txt", "TUD-Campus", "pedestrian", pedestrians,
                       max_frames)
        # Every ground-truth row of the frames scored (MOTChallenge: conf 0 rows are not ground truth).
        rows = [line.split(",") for line in (tud / "gt" / "gt.txt").read_text().splitlines() if line.strip()]
        expected = sum(1 for r in rows if float(r[6]) != 0 and (max_frames is None or int(r[0]) <= max_frames))
        if counts["gt"] != expected:
            sys.exit(f"FAIL: TUD-Campus: {expected} ground-truth rows in the frames scored, the evaluation "
                     f"counted {counts['gt']}")


if __name__ == "__main__":
    main()
