"""scripts/bench_set.py (./odamot bench-set) on the first 6 frames of KITTI 0017
with the fast profile and --demo on 6 frames of vtest.avi: it exits 0, the JSON
has the keys issue 12 names, its figures agree with each other and with the run
folders, the lockstep result equals odamot-run's byte for byte, and the printed
table has a verdict per target that matches the figures.

usage: bench_set_test.py REPO_ROOT BIN_DIR
"""
import json
import pathlib
import subprocess
import sys
import tempfile

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)


def main():
    root, bin_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    source = root / ".." / "shared" / "data" / "kitti_tracking" / "training" / "image_02" / "0017"
    if not source.is_dir():
        print(f"SKIP: {source} is absent (../shared)")
        return 77
    demo_video = pathlib.Path("/usr/share/doc/opencv-doc/examples/data/vtest.avi")
    frames = 6
    with tempfile.TemporaryDirectory(prefix="bench_set_test_") as tmp:
        tmp = pathlib.Path(tmp)
        out_json = tmp / "b.json"
        cmd = [sys.executable, str(root / "scripts" / "bench_set.py"), "--bin", str(bin_dir),
               "--config", str(root / "config" / "fast.yaml"), "--source", str(source), "--json", str(out_json),
               "--max-frames", str(frames), "--logs", str(tmp / "runs")]
        if demo_video.exists():
            cmd += ["--demo", "--demo-config", str(root / "config" / "demo-vtest.yaml")]
        result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            print(result.stderr[-4000:])
            print(f"FAIL: bench_set.py exited {result.returncode}")
            return 1
        r = json.loads(out_json.read_text())
        for key in ("run_fps", "lockstep_fps", "ratio", "realtime_drops", "latency_p95_ms", "rss_mb", "load",
                    "load_before", "targets", "date", "machine", "commit"):
            check(key in r, f"key {key} missing from the JSON")
        check(r.get("frames") == frames, f"frames {r.get('frames')}, expected {frames}")
        check(r["lockstep"]["frames"] == frames, "lockstep played every frame")
        check(r["lockstep"].get("identical_to_run") is True, "lockstep result byte-identical to odamot-run's")
        check(abs(r["ratio"] - r["lockstep_fps"] / r["run_fps"]) < 1e-3, "ratio = lockstep_fps / run_fps")
        check(r["lockstep"].get("pacing") == "window=3", "the lockstep run is paced window=3 by default")
        run = r["run"]
        check(run.get("pipeline_threads") == 2, "odamot-run ran the fast profile's two stage threads")
        check(run.get("features_cpu_s_per_frame", 0) > 0 and run.get("others_cpu_s_per_frame", 0) > 0,
              f"odamot-run's CPU per stage thread: {run}")
        if run.get("features_cpu_s_per_frame", 0) > 0:
            bound = 1 / max(run["features_cpu_s_per_frame"], run["others_cpu_s_per_frame"])
            check(abs(run.get("idle_fps_bound", 0) - bound) < 0.01 * bound + 0.01,
                  f"idle_fps_bound {run.get('idle_fps_bound')} = 1 / the slower stage thread's CPU ({bound:.2f})")
            check(run["features_cpu_s_per_frame"] + run["others_cpu_s_per_frame"] <= run["cpu_s_per_frame"] + 1e-3,
                  "the stage threads' CPU is part of the process's")
        for name in ("odamot-run", "features", "flow", "tracker", "learner", "player", "lcm-logger"):
            check(r["rss_mb"].get(name, 0) > 0, f"peak RSS of {name}")
        for key in ("lockstep", "realtime"):
            # The features process's own split adds up to its CPU as the launcher measured it (rusage).
            split = r[key].get("features_split") or {}
            check(split.get("frames") == r[key]["processed"]["features"] if key == "realtime"
                  else split.get("frames") == frames, f"{key}: the features split counts the frames processed: {split}")
            if split:
                total = split["startup_s"] + split["frames"] * (split["stage_cpu_s_per_frame"] +
                                                                split["rest_cpu_s_per_frame"])
                measured = r[key]["cpu_s_per_frame"]["features"] * r[key]["frames"]
                check(split["stage_cpu_s_per_frame"] > 0 and split["startup_s"] > 0 and
                      abs(total - measured) <= 0.05 * measured + 0.05,
                      f"{key}: features split {split} adds up to {total:.3f} s against rusage's {measured:.3f} s")
        check("The features process's CPU s (its own split): lockstep: stage" in result.stdout,
              "the features split is printed")
        rt = r["realtime"]
        check(rt["frames"] == frames, "the real-rate player played every frame")
        check(r["realtime_drops"] == sum(rt["dropped"].values()), "realtime_drops is the sum over the four nodes")
        for node in ("features", "flow", "tracker", "learner"):
            done = rt["processed"][node] + rt["dropped"][node]
            check(done == frames, f"{node}: processed + dropped = {done}, expected {frames}")
        lat = rt["latency_ms"]
        check(lat.get("frames", 0) > 0 and lat["p50_ms"] <= lat["p95_ms"] <= lat["max_ms"],
              f"image -> TRACKS percentiles ordered: {lat}")
        check(lat.get("frames") == rt["processed"]["tracker"], "one latency per frame the tracker published")
        log_bytes = (pathlib.Path(rt["run_dir"]) / "outputs.lcmlog").stat().st_size
        check(rt["log_bytes"] == log_bytes, "log size as on disk")
        sizes = [r[k]["log_mb_per_1000_frames"] for k in ("lockstep", "realtime", "demo") if k in r]
        check(r["targets"]["log_mb_per_1000_frames"]["value"] == max(sizes), "the largest log per 1000 frames judged")
        for name, t in r["targets"].items():
            value, bound = t["value"], t["bound"]
            expected = (value >= bound) if t["at_least"] else (value <= bound)
            check(t["met"] == expected, f"target {name}: met {t['met']} for {value} against {bound}")
            check(f"| {name} |" in result.stdout, f"target {name} in the printed table")
        for name in ("ratio", "run_fps", "realtime_drops", "latency_p95_ms", "lockstep_identical_to_run",
                     "log_mb_per_1000_frames", "load_before"):
            check(name in r["targets"], f"target {name} judged")
        if demo_video.exists():
            check(r["demo"]["frames"] == frames, "the demo played its frames")
            check("demo_drops" in r["targets"], "demo drops judged")
    print("bench_set: " + ("FAILED" if FAILURES else "ok"))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
