#!/usr/bin/env python3
"""./odamot bench-set: what the LCM process set costs against odamot-run, in one run.

    ./odamot bench-set --json b.json           # pedestrian-coco on KITTI 0017, the issue-12 targets
    ./odamot bench-set --config config/pedestrian-coco.yaml \
        --source ../shared/data/kitti_tracking/training/image_02/0017 --json b.json [--demo]

On one sequence and profile it runs, one after the other:
  1. odamot-run (the whole pipeline in one process): frames/s, CPU s and peak RSS;
  2. the process set in lockstep (config/launch/lockstep.yaml, player pacing --pacing:
     window=3 by default, every frame in order with features and flow working ahead as
     odamot-run's features thread does): frames/s, CPU s per frame and peak RSS of every
     process (the launcher's summary.txt, from rusage), and whether its result file is
     byte-identical to odamot-run's;
  3. the process set at real rate (config/launch/realtime.yaml, the source's own
     frame rate): frames dropped per node, image -> TRACKS latency (from the
     player's per-frame STATUS and the logged TRACKS: no image is recorded),
     CPU s per frame, peak RSS and RSS growth over the sequence (memory.tsv);
  4. with --demo, the demo (./odamot demo: vtest.avi at its own rate, the demo's
     profile): frames dropped per node, and the size of its default log.
It prints a table and each target with its verdict, and writes the figures as
JSON (--json). The load average is sampled before and during the run: timings
mean little on a loaded machine, and the targets assume a load below 1 before it.
What does not depend on the load is printed too: CPU s per frame of odamot-run's
two stage threads (the slower bounds its rate) and of each process of the set
(what 10 Hz asks of the two cores).
"""

import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

NODES = ["features", "flow", "tracker", "learner"]
PROCESSES = NODES + ["player", "lcm-logger"]


def log(message):
    print(f"[bench-set] {message}", file=sys.stderr, flush=True)


class LoadSampler(threading.Thread):
    """The 1-minute load average every few seconds while the benchmark runs."""

    def __init__(self, period_s=2.0):
        super().__init__(daemon=True)
        self.period_s = period_s
        self.samples = []
        self.stop = threading.Event()

    def run(self):
        while not self.stop.is_set():
            self.samples.append(os.getloadavg()[0])
            self.stop.wait(self.period_s)

    def summary(self):
        if not self.samples:
            return {"mean": None, "max": None}
        return {"mean": round(sum(self.samples) / len(self.samples), 2), "max": round(max(self.samples), 2)}


def run_child(argv, label, cwd=None):
    """Runs argv, its stderr passed through with a prefix; returns (exit code, stdout, rusage, wall s)."""
    start = time.monotonic()
    child = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd)
    out_lines = []

    def copy_stderr():
        for line in child.stderr:
            print(f"  {label}| {line.rstrip()}", file=sys.stderr, flush=True)

    def copy_stdout():
        for line in child.stdout:
            out_lines.append(line)

    threads = [threading.Thread(target=copy_stderr, daemon=True), threading.Thread(target=copy_stdout, daemon=True)]
    for t in threads:
        t.start()
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.monotonic() - start
    for t in threads:
        t.join()
    child.returncode = os.waitstatus_to_exitcode(status)
    return child.returncode, "".join(out_lines), usage, wall


def read_summary(run_dir):
    """summary.txt of odamot-launch: module statuses and process resources."""
    modules, resources = {}, {}
    text = (run_dir / "summary.txt").read_text()
    section = None
    for line in text.splitlines():
        if line.startswith("module "):
            section = "modules"
            continue
        if line.startswith("resources process "):
            section = "resources"
            continue
        if line.startswith("resources "):
            _, name, user, system, peak = line.split()
            resources[name] = {"cpu_s": float(user) + float(system), "peak_rss_kb": int(peak)}
        elif section == "modules" and not line.startswith("process "):
            fields = line.split(" ", 7)
            if len(fields) >= 7:
                modules[fields[0]] = {"frames_processed": int(fields[1]), "frames_dropped": int(fields[2]),
                                      "errors": int(fields[3]), "last_error": fields[7].strip('"') if len(fields) > 7 else ""}
    return text, modules, resources


def player_rate(run_dir):
    """(frames, seconds, frames/s) from the player's 'done:' line."""
    text = (run_dir / "player.log").read_text()
    m = re.search(r"done: (\d+) frames in ([\d.]+) s \(([\d.]+) frames/s\)", text)
    if not m:
        raise RuntimeError(f"no 'done:' line in {run_dir / 'player.log'}")
    frames, seconds = int(m.group(1)), float(m.group(2))
    return frames, seconds, frames / seconds if seconds > 0 else 0.0


def memory_growth(run_dir):
    """Per process: RSS once 10 % of the frames are done, at the end, and the growth between (MB)."""
    path = run_dir / "memory.tsv"
    if not path.exists():
        return {}
    rows = {}
    for line in path.read_text().splitlines()[1:]:
        elapsed, name, rss_kb, frames = line.split("\t")
        rows.setdefault(name, []).append((float(elapsed), int(rss_kb), int(frames)))
    out = {}
    for name, samples in rows.items():
        last_frames = samples[-1][2]
        if last_frames > 0:
            # The first sample once a tenth of its frames are done: start-up allocations are behind.
            early = next(s for s in samples if s[2] >= 0.1 * last_frames)
        else:
            early = samples[min(len(samples) - 1, max(0, len(samples) // 10))]
        end = samples[-1]
        out[name] = {"rss_early_mb": round(early[1] / 1024, 1), "rss_end_mb": round(end[1] / 1024, 1),
                     "growth_mb": round((end[1] - early[1]) / 1024, 1)}
    return out


def launch(args, profile, run_id, variables, extra=()):
    argv = [str(args.bin / "odamot-launch"), profile, "--logs", str(args.logs), "--run-id", run_id,
            "--url", args.url, "--prefix", args.prefix]
    if args.dedicated_channels is not None:
        argv += ["--dedicated-channels", args.dedicated_channels]
    for key, value in variables.items():
        argv += ["--set", f"{key}={value}"]
    argv += list(extra)
    code, _, _, wall = run_child(argv, profile)
    run_dir = args.logs / run_id
    if code != 0:
        raise RuntimeError(f"odamot-launch {profile} failed ({code}); see {run_dir}")
    return run_dir, wall


def features_cpu_split(run_dir):
    """The features process's own CPU split (its last stderr line): start-up s, and per frame the stage and the rest."""
    path = run_dir / "features.log"
    text = path.read_text() if path.exists() else ""
    found = re.findall(r"features: CPU s: start-up ([\d.]+); per frame over (\d+) frames: stage ([\d.]+), "
                       r"the rest (-?[\d.]+)", text)
    if not found:
        return None
    startup, frames, stage, rest = found[-1]
    return {"startup_s": float(startup), "frames": int(frames), "stage_cpu_s_per_frame": float(stage),
            "rest_cpu_s_per_frame": float(rest)}


def per_frame(resources, frames):
    return {name: round(r["cpu_s"] / frames, 4) for name, r in resources.items() if frames > 0}


# Issue 12's targets on the 2-core machine (the pedestrian-coco profile, KITTI 0017 at 10 Hz).
TARGETS = {
    "ratio_min": 0.9,            # lockstep frames/s over odamot-run's, in the same run
    "run_fps_min": 15.0,         # odamot-run
    "realtime_drops_max": 0,     # every node, the whole sequence
    "latency_p95_ms_max": 150.0,  # image -> TRACKS at real rate
    "demo_drops_max": 0,         # the vtest demo at its own rate
    "log_mb_per_1000_frames_max": 5.0,
    "load_before_max": 1.0,      # the targets only mean something on a quiet machine
}


def realtime_run(args, run_id, config, source, speed, extra_vars):
    """The set at real rate: drops, image -> TRACKS latency, CPU, memory and log size."""
    run_dir, _ = launch(args, "realtime", run_id,
                        {"config": config, "source": source, "max_frames": args.max_frames, "speed": speed,
                         **extra_vars})
    frames, _, fps = player_rate(run_dir)
    _, modules, resources = read_summary(run_dir)
    timing_json = run_dir / "timing.json"
    code, _, _, _ = run_child([str(args.bin / "odamot-log-results"), "--log", str(run_dir / "outputs.lcmlog"),
                               "--prefix", args.prefix, "--timing", "--json", str(timing_json)], "timing")
    timing = json.loads(timing_json.read_text()) if code == 0 else {}
    drops = {n: modules.get(n, {}).get("frames_dropped") for n in NODES}
    return {"config": config, "source": source, "frames": frames, "played_fps": round(fps, 2),
            "run_dir": str(run_dir), "dropped": drops, "dropped_total": sum(d for d in drops.values() if d is not None),
            "errors": {n: modules.get(n, {}).get("errors") for n in NODES},
            "processed": {n: modules.get(n, {}).get("frames_processed") for n in NODES},
            "latency_ms": timing.get("stages", {}).get("image-to-tracks", {}),
            "cpu_s_per_frame": per_frame(resources, frames),
            "cpu_s_per_frame_total": round(sum(r["cpu_s"] for r in resources.values()) / max(frames, 1), 4),
            "peak_rss_mb": {n: round(r["peak_rss_kb"] / 1024, 1) for n, r in resources.items()},
            "memory": memory_growth(run_dir), "features_split": features_cpu_split(run_dir),
            **log_size(run_dir, frames)}


def log_size(run_dir, frames):
    """The default log's bytes, and per 1000 frames: they grow with the frames (TRACKS and
    STATUS every frame, a model snapshot every recording.model_snapshot_every frames)."""
    log_bytes = (run_dir / "outputs.lcmlog").stat().st_size
    return {"log_bytes": log_bytes, "log_mb_per_1000_frames": round(log_bytes / max(frames, 1) * 1000 / 1e6, 2)}


def check_targets(r):
    """Each target of issue 12 that this run measured: value, bound and whether it is met."""
    checks = {}

    def check(name, value, bound, at_least):
        if value is None:
            return
        checks[name] = {"value": round(value, 3), "bound": bound, "at_least": at_least,
                        "met": value >= bound if at_least else value <= bound}

    check("load_before", r["load_before"][0], TARGETS["load_before_max"], False)
    check("ratio", r.get("ratio"), TARGETS["ratio_min"], True)
    check("run_fps", r.get("run_fps"), TARGETS["run_fps_min"], True)
    if "lockstep" in r and "identical_to_run" in r["lockstep"]:
        checks["lockstep_identical_to_run"] = {"value": r["lockstep"]["identical_to_run"], "bound": True,
                                               "at_least": True, "met": r["lockstep"]["identical_to_run"]}
    check("realtime_drops", r.get("realtime_drops"), TARGETS["realtime_drops_max"], False)
    check("latency_p95_ms", r.get("latency_p95_ms"), TARGETS["latency_p95_ms_max"], False)
    if "demo" in r:
        check("demo_drops", r["demo"]["dropped_total"], TARGETS["demo_drops_max"], False)
    # The largest of the runs: lockstep tracks every frame, as a real-rate run
    # that keeps up does; a real-rate run that drops frames logs less.
    sizes = [r[k]["log_mb_per_1000_frames"] for k in ("lockstep", "realtime", "demo") if k in r]
    if sizes:
        check("log_mb_per_1000_frames", max(sizes), TARGETS["log_mb_per_1000_frames_max"], False)
    return checks


def repository_default(root, relative, what, hint):
    path = (root / relative).resolve()
    if not path.exists():
        raise SystemExit(f"bench-set: no {what} given and the default {root / relative} does not exist; {hint}")
    return str(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", type=Path, required=True, help="build/bin")
    parser.add_argument("--config", default=None,
                        help="pipeline profile (default: config/pedestrian-coco.yaml, the profile of the targets)")
    parser.add_argument("--source", default=None,
                        help="sequence: KITTI image_02/SSSS, MOT folder or video "
                             "(default: ../shared/data/kitti_tracking/training/image_02/0017)")
    parser.add_argument("--json", type=Path, default=None, help="where the figures go (default: <logs>/bench-set.json)")
    parser.add_argument("--max-frames", type=int, default=-1, help="first N frames only (-1: all)")
    parser.add_argument("--speed", default="1", help="real-time speed factor of the real-rate run")
    parser.add_argument("--logs", type=Path, default=None, help="run folders (default: <repo>/logs/bench-set-<time>)")
    parser.add_argument("--skip", default="", help="comma-separated: run, lockstep, realtime")
    parser.add_argument("--demo", action="store_true",
                        help="also run the demo's set at real rate (vtest.avi, --demo-config): drops, log size")
    parser.add_argument("--demo-source", default="/usr/share/doc/opencv-doc/examples/data/vtest.avi",
                        help="the demo's video (Debian opencv-doc)")
    parser.add_argument("--demo-config", default=None,
                        help="the demo's profile (default: the one scripts/demo.sh uses)")
    parser.add_argument("--set", dest="launch_sets", action="append", default=[],
                        help="extra NAME=VALUE for both launch profiles (e.g. encoding=png); features_threads=N "
                             "gives odamot-run the same OpenCV threads (runtime.opencv_threads=N)")
    parser.add_argument("--dedicated-channels", default=None,
                        help="odamot-launch --dedicated-channels for every set (\"\": everything on one bus, the "
                             "setting before dedicated buses; default: the profiles')")
    parser.add_argument("--pacing", default="window=3",
                        help="the lockstep run's player pacing: lockstep (frame t+1 once MODELS(t) is in) or "
                             "window=K (K frames in flight, every frame in order, the same outputs)")
    args = parser.parse_args()

    root = Path(__file__).resolve().parent.parent
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    args.logs = (args.logs or root / "logs" / f"bench-set-{stamp}").resolve()
    args.json = args.json or args.logs / "bench-set.json"
    config = str(Path(args.config).resolve()) if args.config else repository_default(
        root, "config/pedestrian-coco.yaml", "--config",
        "the targets are for the ConvNet profile; give another with --config config/pedestrian-inria.yaml")
    source = str(Path(args.source).resolve()) if args.source else repository_default(
        root, "../shared/data/kitti_tracking/training/image_02/0017", "--source", "give a sequence with --source")
    demo_config = None
    if args.demo:
        if not Path(args.demo_source).exists():
            raise SystemExit(f"bench-set: --demo: {args.demo_source} not found (Debian package opencv-doc)")
        demo_config = str(Path(args.demo_config).resolve()) if args.demo_config else demo_profile(root)
    args.logs.mkdir(parents=True, exist_ok=True)
    # A bus of its own: other runs on this host (tests, demos) never see this one; ports ten apart, so
    # that the dedicated channels' buses (port + 1 to + 7) of one run are no other run's port; below
    # 32768, where the kernel gives out no ephemeral port (an ephemeral UDP port of any program on one
    # of them would make LCM's bind fail).
    port = 20000 + (os.getpid() % 1200) * 10
    args.url = f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=8388608"
    args.prefix = "bench_"
    skip = set(filter(None, args.skip.split(",")))
    extra_vars = dict(s.split("=", 1) for s in args.launch_sets)

    load_before = [round(x, 2) for x in os.getloadavg()]
    log(f"{config} on {source}; load before {load_before}; runs in {args.logs}")
    if load_before[0] >= 1:
        log(f"the load is {load_before[0]}: timings will be low and noisy (the targets assume a load below 1)")
    sampler = LoadSampler()
    sampler.start()
    result = {
        "config": config, "source": source, "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine(),
                    "kernel": platform.release()},
        "load_before": load_before,
    }
    try:
        result["commit"] = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                                          capture_output=True, text=True).stdout.strip()
    except OSError:
        result["commit"] = ""
    steps = [s for s in ("run", "lockstep", "realtime") if s not in skip] + (["demo"] if args.demo else [])
    step = 0
    run_results = None

    if "run" in steps:
        step += 1
        log(f"{step}/{len(steps)} odamot-run")
        out_dir = args.logs / "run"
        # The thread budget the set's features process gets, so that the ratio compares like with like.
        run_sets = ["--set", f"runtime.opencv_threads={extra_vars['features_threads']}"] \
            if "features_threads" in extra_vars else []
        code, stdout, usage, wall = run_child(
            [str(args.bin / "odamot-run"), "--config", config, "--source", source, "--out", str(out_dir),
             "--max-frames", str(args.max_frames)] + run_sets, "run")
        if code != 0:
            raise SystemExit(f"bench-set: odamot-run failed ({code})")
        m = re.search(r", (\d+) frames at ([\d.]+) frames/s; results in (\S+)", stdout)
        if not m:
            raise SystemExit(f"bench-set: no frame rate in odamot-run's output:\n{stdout}")
        threads = re.search(r"CPU s per frame: features stage ([\d.]+), the other stages and the source ([\d.]+) "
                            r"\(runtime.pipeline_threads (\d+)\)", stdout)
        frames = int(m.group(1))
        run_results = Path(m.group(3))
        result["frames"] = frames
        result["run_fps"] = round(float(m.group(2)), 2)
        result["run"] = {"frames": frames, "fps": result["run_fps"], "wall_s": round(wall, 2),
                         "cpu_s": round(usage.ru_utime + usage.ru_stime, 2),
                         "cpu_s_per_frame": round((usage.ru_utime + usage.ru_stime) / max(frames, 1), 4),
                         "peak_rss_mb": round(usage.ru_maxrss / 1024, 1)}
        if threads:
            features_s, others_s, pipeline_threads = float(threads.group(1)), float(threads.group(2)), \
                int(threads.group(3))
            # The stage threads' own CPU: with two, the slower one sets the pace on an idle machine.
            bound_s = max(features_s, others_s) if pipeline_threads == 2 else features_s + others_s
            result["run"].update({"pipeline_threads": pipeline_threads, "features_cpu_s_per_frame": features_s,
                                  "others_cpu_s_per_frame": others_s,
                                  "idle_fps_bound": round(1 / bound_s, 2) if bound_s > 0 else None})

    if "lockstep" in steps:
        step += 1
        log(f"{step}/{len(steps)} process set, lockstep")
        run_dir, wall = launch(args, "lockstep", "lockstep",
                               {"config": config, "source": source, "max_frames": args.max_frames,
                                "pacing": args.pacing, **extra_vars})
        frames, seconds, fps = player_rate(run_dir)
        _, modules, resources = read_summary(run_dir)
        entry = {"frames": frames, "fps": round(fps, 2), "seconds": seconds, "run_dir": str(run_dir),
                 "pacing": args.pacing,
                 "cpu_s_per_frame": per_frame(resources, frames),
                 "cpu_s_per_frame_total": round(sum(r["cpu_s"] for r in resources.values()) / max(frames, 1), 4),
                 "peak_rss_mb": {n: round(r["peak_rss_kb"] / 1024, 1) for n, r in resources.items()},
                 "memory": memory_growth(run_dir),
                 "features_split": features_cpu_split(run_dir)}
        entry.update(log_size(run_dir, frames))
        first_row = run_results.read_text().split("\n", 1)[0] if run_results is not None else ""
        if run_results is not None and "," not in first_row:
            # The recorded TRACKS as a KITTI result file (the type column of
            # odamot-run's), compared with odamot-run's byte for byte.
            fields = first_row.split()
            category = "car" if len(fields) > 2 and fields[2] == "Car" else "pedestrian"
            rows = run_dir / "results"
            code, _, _, _ = run_child([str(args.bin / "odamot-log-results"), "--log", str(run_dir / "outputs.lcmlog"),
                                       "--prefix", args.prefix, "--out", str(rows), "--class", category], "log-results")
            produced = rows / run_results.name
            entry["identical_to_run"] = code == 0 and produced.exists() and \
                produced.read_bytes() == run_results.read_bytes()
        result["lockstep"] = entry
        result["lockstep_fps"] = entry["fps"]
        if "run_fps" in result and result["run_fps"] > 0:
            result["ratio"] = round(entry["fps"] / result["run_fps"], 3)

    if "realtime" in steps:
        step += 1
        log(f"{step}/{len(steps)} process set, real rate (speed {args.speed})")
        entry = realtime_run(args, "realtime", config, source, args.speed, extra_vars)
        result["realtime"] = entry
        result["realtime_drops"] = entry["dropped_total"]
        result["latency_p50_ms"] = entry["latency_ms"].get("p50_ms")
        result["latency_p95_ms"] = entry["latency_ms"].get("p95_ms")
        result["latency_max_ms"] = entry["latency_ms"].get("max_ms")
        if "lockstep" in result and entry["played_fps"] > 0:
            # What the source's rate asks of the machine, from the lockstep run's CPU (every frame
            # processed, so not lowered by drops): the features process must finish a frame within
            # the frame period, and all processes together must fit in the cores, with room to spare
            # or the features process gets less than a core when it needs it and falls behind.
            ls = result["lockstep"]
            entry["budget"] = {
                "period_ms": round(1000 / entry["played_fps"], 1),
                "features_cpu_ms_per_frame": round(1000 * ls["cpu_s_per_frame"].get("features", 0), 1),
                "cores_needed": round(ls["cpu_s_per_frame_total"] * entry["played_fps"], 2),
                "cores": os.cpu_count()}

    if "demo" in steps:
        step += 1
        log(f"{step}/{len(steps)} the demo: {Path(demo_config).name} on {Path(args.demo_source).name} at real rate")
        result["demo"] = realtime_run(args, "demo", demo_config, args.demo_source, "1", extra_vars)

    sampler.stop.set()
    sampler.join()
    result["load"] = sampler.summary()
    # Peak RSS per process: odamot-run's, and each process of the set at real rate (else lockstep).
    rss = {}
    if "run" in result:
        rss["odamot-run"] = result["run"]["peak_rss_mb"]
    for key in ("lockstep", "realtime"):
        if key in result:
            rss.update({n: v for n, v in result[key]["peak_rss_mb"].items()})
    result["rss_mb"] = rss
    result["targets"] = check_targets(result)

    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print_table(result)
    log(f"figures in {args.json}")


def demo_profile(root):
    """The profile scripts/demo.sh runs by default (its `config=` line), so --demo measures the demo."""
    m = re.search(r'^config="\$root/([^"]+)"', (root / "scripts" / "demo.sh").read_text(), re.MULTILINE)
    if not m:
        raise SystemExit("bench-set: --demo: no default config= line in scripts/demo.sh; give --demo-config")
    return str((root / m.group(1)).resolve())


def print_table(r):
    def fmt(v, spec="{:.2f}"):
        return "-" if v is None else spec.format(v)

    print(f"bench-set: {Path(r['config']).name} on {Path(r['source']).name}, {r.get('frames', '?')} frames, "
          f"{r['machine']['cpus']} CPUs, load before {r['load_before'][0]}, during {r['load']['mean']} "
          f"(max {r['load']['max']}), {r['date']}, commit {r['commit']}")
    print()
    print("| run | frames/s | CPU s/frame | note |")
    print("|---|---:|---:|---|")
    if "run" in r:
        run = r["run"]
        note = "one process"
        if "features_cpu_s_per_frame" in run:
            note += (f", {run['pipeline_threads']} stage threads: features {run['features_cpu_s_per_frame']:.3f}, "
                     f"the rest {run['others_cpu_s_per_frame']:.3f} CPU s/frame, at most "
                     f"{fmt(run['idle_fps_bound'])} frames/s on an idle machine")
        print(f"| odamot-run | {fmt(r['run_fps'])} | {fmt(run['cpu_s_per_frame'], '{:.3f}')} | {note} |")
    if "lockstep" in r:
        ls = r["lockstep"]
        note = f"pacing {ls['pacing']}, ratio {fmt(r.get('ratio'), '{:.2f}')}"
        if "identical_to_run" in ls:
            note += ", results " + ("byte-identical to odamot-run" if ls["identical_to_run"] else "DIFFER from odamot-run")
        note += f", log {ls['log_bytes'] / 1e6:.2f} MB"
        print(f"| process set, lockstep | {fmt(ls['fps'])} | {fmt(ls['cpu_s_per_frame_total'], '{:.3f}')} | {note} |")
    for key, label in (("realtime", "process set, real rate"), ("demo", "demo, real rate")):
        if key not in r:
            continue
        rt = r[key]
        lat = rt["latency_ms"]
        print(f"| {label} | {fmt(rt['played_fps'])} played | "
              f"{fmt(rt['cpu_s_per_frame_total'], '{:.3f}')} | {rt['frames']} frames, dropped {rt['dropped_total']}, "
              f"image -> TRACKS p50/p95/max {fmt(lat.get('p50_ms'), '{:.0f}')}/{fmt(lat.get('p95_ms'), '{:.0f}')}/"
              f"{fmt(lat.get('max_ms'), '{:.0f}')} ms, log {rt['log_bytes'] / 1e6:.2f} MB |")
    if "budget" in r.get("realtime", {}):
        b = r["realtime"]["budget"]
        print(f"\nAt the real rate (a frame every {b['period_ms']:.0f} ms) the set needs {b['cores_needed']:.2f} of "
              f"{b['cores']} cores (lockstep CPU s/frame x frames/s), and the features process "
              f"{b['features_cpu_ms_per_frame']:.0f} ms of CPU per frame; both must leave room for 0 drops.")
    splits = [(label, r[key]["features_split"]) for key, label in
              (("lockstep", "lockstep"), ("realtime", "real rate"), ("demo", "demo"))
              if r.get(key, {}).get("features_split")]
    if splits:
        # The same stage as odamot-run's features thread, against what the process spends around it.
        ref = r.get("run", {}).get("features_cpu_s_per_frame")
        print("\nThe features process's CPU s (its own split): " + "; ".join(
            f"{label}: stage {s['stage_cpu_s_per_frame']:.4f} a frame, the rest {s['rest_cpu_s_per_frame']:.4f}, "
            f"start-up {s['startup_s']:.2f} s" for label, s in splits) +
            (f" (odamot-run's features thread: {ref:.4f} a frame)" if ref is not None else "") + ".")
    print()
    ls = r.get("lockstep", {})
    rt = r.get("realtime", {})
    demo = r.get("demo")
    columns = ["lockstep CPU s/frame", "real-rate CPU s/frame", "real-rate dropped"]
    columns += ["demo dropped"] if demo else []
    columns += ["peak RSS MB", "RSS growth MB"]
    print("| process | " + " | ".join(columns) + " |")
    print("|---|" + "---:|" * len(columns))
    for name in PROCESSES:
        mem = (rt.get("memory") or ls.get("memory") or (demo or {}).get("memory") or {}).get(name, {})
        cells = [fmt(ls.get("cpu_s_per_frame", {}).get(name), "{:.4f}"),
                 fmt(rt.get("cpu_s_per_frame", {}).get(name), "{:.4f}"),
                 fmt(rt.get("dropped", {}).get(name), "{}")]
        cells += [fmt(demo["dropped"].get(name), "{}")] if demo else []
        peak = r["rss_mb"].get(name, (demo or {}).get("peak_rss_mb", {}).get(name))
        cells += [fmt(peak, "{:.0f}"), fmt(mem.get("growth_mb"), "{:.1f}")]
        print(f"| {name} | " + " | ".join(cells) + " |")
    if "run" in r:
        print(f"| odamot-run | {fmt(r['run']['cpu_s_per_frame'], '{:.4f}')} | | |{' |' if demo else ''} "
              f"{fmt(r['run']['peak_rss_mb'], '{:.0f}')} | |")
    print()
    print("| target (issue 12) | measured | wanted | met |")
    print("|---|---:|---:|---|")
    for name, t in r["targets"].items():
        wanted = ("yes" if t["bound"] is True else f"≥ {t['bound']}") if t["at_least"] else f"≤ {t['bound']}"
        value = "yes" if t["value"] is True else "no" if t["value"] is False else fmt(t["value"], "{:g}")
        print(f"| {name} | {value} | {wanted} | {'yes' if t['met'] else 'NO'} |")
    if r["targets"].get("load_before", {}).get("met") is False:
        print(f"(load before the run {r['load_before'][0]} >= 1: the timing targets are not judged fairly here)")


if __name__ == "__main__":
    main()
