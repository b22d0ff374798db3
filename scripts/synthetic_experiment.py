#!/usr/bin/env python3
"""The paper's domain-adaptation experiment on synthetic data.

A car detector is pre-trained (odamot-pretrain, logistic regression with hard
negatives) on sequences rendered in the *source* style; every tracker variant
then runs on sequences rendered in the *target* style, and MOTA (KITTI rules,
class car) is averaged over the target seeds.

  scripts/synthetic_experiment.py --bin build/bin --work /tmp/synth-exp
      [--seeds 101,102,103,104,105] [--frames 60] [--width 620] [--height 188]
      [--config config/fast.yaml] [--set key=value ...] [--check] [--markdown]

--check exits 1 unless mean MOTA orders ODAMOT > CIT > CFT and ODAMOT >= SORT.
Everything is deterministic: the same arguments give the same numbers.
"""
import argparse
import json
import pathlib
import subprocess
import sys

MODES = ["odamot", "cit", "cft", "sort"]
TRAIN_SEEDS = [1, 2]


def run(cmd):
    result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"command failed ({result.returncode}): {' '.join(cmd)}\n{result.stdout}")
    return result.stdout


def synth(bin_dir, out, style, seed, args):
    image_dir = out / "image_02" / f"{seed:04d}"
    if not image_dir.exists():
        # The style preset, with the target's appearance overrides, as odamot-synth's YAML.
        out.mkdir(parents=True, exist_ok=True)
        config = out / "synth.yaml"
        overrides = args.target_appearance if style == "target" else []
        config.write_text(f"synth:\n  style: {style}\n" + ("  appearance:\n" if overrides else "") +
                          "".join(f"    {o.replace('=', ': ', 1)}\n" for o in overrides))
        run([str(bin_dir / "odamot-synth"), "--out", str(out), "--config", str(config), "--seed", str(seed),
             "--sequence", str(seed), "--frames", str(args.frames), "--width", str(args.width),
             "--height", str(args.height)])
    return image_dir, out / "label_02" / f"{seed:04d}.txt"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, type=pathlib.Path, help="folder of the odamot-* executables")
    ap.add_argument("--work", required=True, type=pathlib.Path, help="scratch folder (sequences, results)")
    ap.add_argument("--config", default=str(pathlib.Path(__file__).resolve().parent.parent / "config" / "fast.yaml"))
    ap.add_argument("--seeds", default="101,102,103,104,105")
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--width", type=int, default=620)
    ap.add_argument("--height", type=int, default=188)
    ap.add_argument("--style", default="target", choices=["source", "target"],
                    help="style of the evaluation sequences (source: for tuning, never the test style)")
    ap.add_argument("--modes", default=",".join(MODES))
    ap.add_argument("--target-appearance", action="append", default=[],
                    help="override of the target style's appearance, e.g. blur_sigma=0.8")
    ap.add_argument("--set", action="append", default=[], help="config override for odamot-run")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    modes = args.modes.split(",")
    args.work.mkdir(parents=True, exist_ok=True)

    model = args.work / f"car_source_{args.width}x{args.height}_{args.frames}.yaml"
    if not model.exists():
        sources = []
        for seed in TRAIN_SEEDS:
            images, labels = synth(args.bin, args.work / "source", "source", seed, args)
            sources += ["--source", f"kitti:{labels}:{images}:Car"]
        run([str(args.bin / "odamot-pretrain"), "train", *sources, "--rows", "4", "--cols", "10",
             "--category", "car", "--out", str(model)])

    mota = {m: [] for m in modes}
    rows = {m: [] for m in modes}
    tag = "_".join(s.replace("/", "-") for s in args.set) or "defaults"
    for seed in seeds:
        images, _ = synth(args.bin, args.work / args.style, args.style, seed, args)
        for mode in modes:
            out = args.work / "results" / args.style / tag / mode
            cmd = [str(args.bin / "odamot-run"), "--config", args.config, "--source", str(images), "--mode", mode,
                   "--out", str(out), "--set", f"detector.model={model}", "--set", "detector.category=car"]
            for s in args.set:
                cmd += ["--set", s]
            run(cmd)
            combined = json.loads((out / f"{seed:04d}.json").read_text())["combined"]
            scores = dict(combined["figures"], ids=combined["counts"]["ids"])
            mota[mode].append(scores["mota"])
            rows[mode].append(scores)

    def mean(values):
        return sum(values) / len(values)

    keys = ["mota", "motp", "recall", "precision", "ids", "hota", "idf1"]
    sep = " | " if args.markdown else "  "
    header = ["mode"] + [k.upper() for k in keys] + ["MOTA per seed"]
    print(sep.join(header))
    if args.markdown:
        print("|".join(["---"] * len(header)))
    for mode in modes:
        cells = [mode]
        for k in keys:
            values = [r.get(k) for r in rows[mode] if r.get(k) is not None]
            cells.append(f"{100 * mean(values):.2f}" if k != "ids" and values else f"{mean(values):.1f}" if values else "n/a")
        cells.append(" ".join(f"{100 * v:.1f}" for v in mota[mode]))
        print(sep.join(cells))
    m = {mode: mean(v) for mode, v in mota.items()}
    if set(m) != set(MODES):
        return
    print(f"margins (mean MOTA, points): ODAMOT-CIT {100 * (m['odamot'] - m['cit']):+.2f}, "
          f"CIT-CFT {100 * (m['cit'] - m['cft']):+.2f}, ODAMOT-SORT {100 * (m['odamot'] - m['sort']):+.2f}")
    ok = m["odamot"] > m["cit"] > m["cft"] and m["odamot"] >= m["sort"]
    print("ordering ODAMOT > CIT > CFT and ODAMOT >= SORT: " + ("holds" if ok else "DOES NOT HOLD"))
    if args.check and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
