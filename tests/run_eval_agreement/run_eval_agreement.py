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
import subprocess
import sys


def run(cmd):
    result = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"FAIL: command failed ({result.returncode}): {' '.join(map(str, cmd))}\n{result.stdout}")
    return result.stdout


def mot_layout(kitti_images, kitti_labels, out):
    """The synthetic KITTI sequence as a MOTChallenge sequence: img1/000001.png.., gt/gt.txt, seqinfo.ini."""
    if out.exists():
        shutil.rmtree(out)
    (out / "img1").mkdir(parents=True)
    (out / "gt").mkdir()
    images = sorted(kitti_images.glob("*.png"))
    for i, image in enumerate(images):
        shutil.copy(image, out / "img1" / f"{i + 1:06d}.png")
    rows = []
    for line in kitti_labels.read_text().splitlines():
        f = line.split()
        if not f or f[2] != "Car":
            continue
        frame, track = int(f[0]), int(f[1])
        left, top, right, bottom = map(float, f[6:10])
        rows.append(f"{frame + 1},{track},{left:.2f},{top:.2f},{right - left:.2f},{bottom - top:.2f},1,-1,-1,-1")
    (out / "gt" / "gt.txt").write_text("\n".join(rows) + "\n")
    (out / "seqinfo.ini").write_text(f"[Sequence]\nname={out.name}\nimDir=img1\nframeRate=10\n"
                                     f"seqLength={len(images)}\nimWidth=480\nimHeight=160\nimExt=.png\n")
    return out / "gt" / "gt.txt"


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
    run([args.bin / "odamot-synth", "--out", args.work / "source", "--style", "source", "--seed", "7", "--sequence",
         "7", "--frames", "20", "--width", "480", "--height", "160"])
    run([args.bin / "odamot-synth", "--out", args.work / "target", "--style", "target", "--seed", "8", "--sequence",
         "8", "--frames", "25", "--width", "480", "--height", "160"])
    model = args.work / "car.yaml"
    run([args.bin / "odamot-pretrain", "train", "--source",
         f"kitti:{args.work}/source/label_02/0007.txt:{args.work}/source/image_02/0007:Car", "--rows", "4", "--cols",
         "10", "--rounds", "1", "--category", "car", "--out", model])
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
