"""What the Python end-to-end tests share: running a tool, a synthetic car
detector, and a synthetic KITTI sequence laid out as a MOTChallenge one.

The tests import it with tests/support/python on sys.path.
"""
import shutil
import subprocess
import sys


def run(cmd, expect=0):
    """Runs cmd (any path-like items) and returns its CompletedProcess; exits
    the test naming the command and its output when it exits otherwise than
    `expect`."""
    result = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != expect:
        sys.exit(f"FAIL: exit {result.returncode}, expected {expect}: {' '.join(map(str, cmd))}\n"
                 f"{result.stdout}\n{result.stderr}")
    return result


def synthetic_car_detector(bin_dir, work, target_frames):
    """A car detector that fires on the synthetic sequences: trained on a
    source-style sequence (seed 7, 20 frames) in work/source, with a
    target-style sequence (seed 8, `target_frames` frames) in work/target to
    run it on. Returns the model file."""
    run([bin_dir / "odamot-synth", "--out", work / "source", "--style", "source", "--seed", "7", "--sequence", "7",
         "--frames", "20", "--width", "480", "--height", "160"])
    run([bin_dir / "odamot-synth", "--out", work / "target", "--style", "target", "--seed", "8", "--sequence", "8",
         "--frames", str(target_frames), "--width", "480", "--height", "160"])
    model = work / "car.yaml"
    run([bin_dir / "odamot-pretrain", "train", "--source",
         f"kitti:{work}/source/label_02/0007.txt:{work}/source/image_02/0007:Car", "--rows", "4", "--cols", "10",
         "--rounds", "1", "--category", "car", "--out", model])
    return model


def mot_layout(kitti_images, kitti_labels, out):
    """A synthetic KITTI sequence (480 x 160, 10 frames/s) as a MOTChallenge
    sequence in `out`: img1/000001.png.., gt/gt.txt with the Car rows (frames
    1-based), seqinfo.ini. Returns the ground-truth file."""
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
