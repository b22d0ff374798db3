"""odamot-view under Xvfb: a live window over real LCM (udpm, a port of this
test alone). The test publishes IMAGE, TRACKS and STATUS with boxes it
chooses, takes a screenshot of the X display (xwd), and checks that the window
shows the picture the viewer also wrote as PNG, with each box's outline
exactly where TRACKS puts it; presses space and n (xdotool) to pause and step;
then checks --headless, and a recorded log over its source frames.

usage: view_test.py BIN_DIR [SCREENSHOT.png]
The optional second argument keeps the screenshot (docs/images).
"""
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import lcm
import numpy as np
from odamot import header_t, image_t, module_status_t, track_list_t, track_t

PID = os.getpid()
# Below the ephemeral ports (32768), dedicated buses included (odamot_test/unique_bus.hpp).
URL = f"udpm://239.255.76.67:{20000 + PID % 12000}?ttl=0&recv_buf_size=8388608"
PREFIX = f"v{PID}_"
WIDTH, HEIGHT = 320, 240
BACKGROUND = (96, 112, 128)  # BGR
FRAMES = 6
FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)
        print("FAIL: " + message)


def box_of(track, frame):
    """Where the test puts each track in each frame: x, y, w, h (integers, so that pixels are exact)."""
    if track == 7:
        return 40 + 12 * frame, 50, 90, 110
    return 200, 30 + 5 * frame, 60, 60


def header(frame):
    h = header_t()
    h.sequence = "view-test"
    h.frame = frame
    h.utime = frame * 100000
    return h


def image_msg(frame):
    msg = image_t()
    msg.header = header(frame)
    msg.width, msg.height, msg.encoding = WIDTH, HEIGHT, image_t.ENCODING_BGR
    pixels = np.empty((HEIGHT, WIDTH, 3), np.uint8)
    pixels[:] = BACKGROUND
    msg.data = pixels.tobytes()
    msg.size = len(msg.data)
    return msg


def tracks_msg(frame):
    msg = track_list_t()
    msg.header = header(frame)
    for tid in (7, 12):
        t = track_t()
        t.id = tid
        t.box = [float(v) for v in box_of(tid, frame)]
        t.score = 0.75
        t.state = track_t.STATE_TRACKED
        msg.tracks.append(t)
    msg.num_tracks = len(msg.tracks)
    return msg


def status_msg(frame, processed):
    msg = module_status_t()
    msg.header = header(frame)
    msg.module = "tracker"
    msg.wall_utime = int(time.time() * 1e6)
    msg.state = module_status_t.STATE_RUNNING
    msg.frames_processed = processed
    msg.input_lag_ms = 25.0
    msg.last_error = ""
    return msg


def read_xwd(path):
    """An XWD screenshot (ZPixmap, 24-bit TrueColor in 24- or 32-bit pixels) as an H x W x 3 BGR array."""
    data = pathlib.Path(path).read_bytes()
    fields = np.frombuffer(data[:100], ">u4")
    header_size, width, height, byte_order = int(fields[0]), int(fields[4]), int(fields[5]), int(fields[7])
    bits_per_pixel, bytes_per_line, ncolors = int(fields[11]), int(fields[12]), int(fields[19])
    if bits_per_pixel not in (24, 32):
        raise RuntimeError(f"{path}: {bits_per_pixel} bits per pixel, expected 24 or 32")
    start = header_size + 12 * ncolors
    rows = np.frombuffer(data[start:start + height * bytes_per_line], np.uint8).reshape(height, bytes_per_line)
    step = bits_per_pixel // 8
    pixels = rows[:, :width * step].reshape(height, width, step)
    if byte_order == 0:  # LSBFirst: blue, green, red (, unused)
        return pixels[:, :, :3]
    return pixels[:, :, step - 1:step - 4:-1]


def read_png(path):
    import PIL.Image
    rgb = np.asarray(PIL.Image.open(path).convert("RGB"))
    return rgb[:, :, ::-1]


def find(picture, screen):
    """The (x, y) where `picture` appears in `screen` pixel for pixel, or None."""
    h, w = picture.shape[:2]
    for y in range(0, screen.shape[0] - h + 1):
        row = screen[y]
        for x in range(0, screen.shape[1] - w + 1):
            if np.array_equal(row[x:x + w], picture[0]) and np.array_equal(screen[y:y + h, x:x + w], picture):
                return x, y
    return None


def check_boxes(label, picture, frame):
    """Each box's outline is drawn, in one colour of its own, exactly on the
    pixels TRACKS gives; inside and beyond it the image is untouched."""
    background = np.array(BACKGROUND, np.uint8)
    colours = []
    for tid in (7, 12):
        x, y, w, h = box_of(tid, frame)
        edges = [picture[y, x:x + w], picture[y + h - 1, x:x + w], picture[y:y + h, x], picture[y:y + h, x + w - 1]]
        colour = edges[0][0]
        uniform = all((e == colour).all() for e in edges)
        check(uniform and not (colour == background).all(),
              f"{label}: track {tid}'s outline at x {x}..{x + w - 1}, y {y}..{y + h - 1} is not one drawn colour")
        # A quarter in: off the trails, which run through the centres.
        check((picture[y + h // 4, x + w // 4] == background).all(),
              f"{label}: the inside of track {tid}'s box is not the image")
        check((picture[y + h + 4, x + w + 4] == background).all(), f"{label}: beyond track {tid}'s box is not the image")
        colours.append(tuple(colour))
    check(colours[0] != colours[1], f"{label}: two tracks share a colour {colours}")


def wait_for(predicate, seconds, what):
    deadline = time.time() + seconds
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    FAILURES.append("timed out waiting for " + what)
    print("FAIL: timed out waiting for " + what)
    return False


def publish_run(lc, frames):
    lc.publish(PREFIX + "STATUS", status_msg(0, 0).encode())
    for f in range(frames):
        lc.publish(PREFIX + "IMAGE", image_msg(f).encode())
        lc.publish(PREFIX + "TRACKS", tracks_msg(f).encode())
        if f == frames - 1:
            lc.publish(PREFIX + "STATUS", status_msg(f, f + 1).encode())
        time.sleep(0.15)


def wait_listening(viewer, label):
    """Reads the viewer's stderr up to its "listening on" line (Qt may say things first)."""
    seen = []
    for line in viewer.stderr:
        seen.append(line)
        if "listening on" in line:
            return
    check(False, f"{label} did not start listening: {''.join(seen)!r}")


def live_window(bin_dir, work, display, keep):
    out = work / "window-pngs"
    runtime = work / "xdg-runtime"
    runtime.mkdir(mode=0o700)
    env = dict(os.environ, DISPLAY=display, QT_QPA_PLATFORM="xcb", XDG_RUNTIME_DIR=str(runtime))
    viewer = subprocess.Popen([str(bin_dir / "odamot-view"), "--url", URL, "--prefix", PREFIX, "--out", str(out)],
                              env=env, stderr=subprocess.PIPE, text=True)
    try:
        wait_listening(viewer, "odamot-view")
        time.sleep(1.0)  # the window maps while the feed is idle
        lc = lcm.LCM(URL)
        last = out / f"{FRAMES - 1:06d}.png"
        for attempt in range(3):  # the first frames may go by before the window is up
            publish_run(lc, FRAMES)
            if wait_for(last.exists, 10, f"{last.name} from the window viewer"):
                break
        time.sleep(1.5)  # let the window paint the last picture
        shot = work / "screen.xwd"
        subprocess.run(["xwd", "-root", "-silent", "-display", display, "-out", str(shot)], check=True)
        pause_and_step(lc, display, out)
    finally:
        viewer.send_signal(signal.SIGINT)
        try:
            viewer.wait(10)
        except subprocess.TimeoutExpired:
            viewer.kill()
    check(viewer.returncode == 0, f"odamot-view exited {viewer.returncode} on SIGINT")
    screen = read_xwd(shot)
    picture = read_png(last)
    where = find(picture, screen)
    check(where is not None, "the window on the X display does not show the picture the viewer wrote")
    if where is not None:
        x0, y0 = where
        shown = screen[y0:y0 + picture.shape[0], x0:x0 + picture.shape[1]]
        check_boxes("screenshot", shown, FRAMES - 1)
        print(f"window at ({x0}, {y0}) shows the {picture.shape[1]}x{picture.shape[0]} picture of frame {FRAMES - 1}; "
              "boxes where TRACKS put them")
        if keep:
            import PIL.Image
            PIL.Image.fromarray(np.ascontiguousarray(shown[:, :, ::-1])).save(keep)
    status_row = picture[HEIGHT:, :]
    check((status_row != status_row[0, 0]).any(), "no status lines under the picture")


def press(display, key):
    env = dict(os.environ, DISPLAY=display)
    window = subprocess.run(["xdotool", "search", "--sync", "--name", "odamot view"], env=env, check=True,
                            stdout=subprocess.PIPE, text=True).stdout.split()[0]
    subprocess.run(["xdotool", "windowfocus", "--sync", window], env=env, check=True)
    subprocess.run(["xdotool", "key", "--clearmodifiers", key], env=env, check=True)
    time.sleep(0.7)


def pause_and_step(lc, display, out):
    """Space pauses (new frames are not shown), n shows the next one, space plays on from the newest."""
    def shown():
        return sorted(int(p.name[:6]) for p in out.glob("*.png"))

    before = shown()
    press(display, "space")
    for f in range(FRAMES, FRAMES + 4):
        lc.publish(PREFIX + "IMAGE", image_msg(f).encode())
        lc.publish(PREFIX + "TRACKS", tracks_msg(f).encode())
        time.sleep(0.15)
    time.sleep(1.0)
    check(shown() == before, f"paused, yet frames were shown: {sorted(set(shown()) - set(before))}")
    press(display, "n")
    wait_for(lambda: len(shown()) == len(before) + 1, 10, "the first step")
    press(display, "n")
    wait_for(lambda: len(shown()) == len(before) + 2, 10, "the second step")
    check(shown() == before + [FRAMES, FRAMES + 1], f"two steps showed {sorted(set(shown()) - set(before))}")
    press(display, "space")
    wait_for(lambda: len(shown()) == len(before) + 3, 10, "playing on")
    check(shown() == before + [FRAMES, FRAMES + 1, FRAMES + 3],
          f"playing again showed {sorted(set(shown()) - set(before))}, expected the newest frame {FRAMES + 3}")
    print(f"keys: space paused, n stepped to frames {FRAMES} and {FRAMES + 1}, space played on at {FRAMES + 3}")


def headless(bin_dir, work):
    out = work / "headless"
    viewer = subprocess.Popen([str(bin_dir / "odamot-view"), "--url", URL, "--prefix", PREFIX, "--headless", "--out",
                               str(out), "--frames", str(FRAMES)], stderr=subprocess.PIPE, text=True)
    wait_listening(viewer, "odamot-view --headless")
    lc = lcm.LCM(URL)
    publish_run(lc, FRAMES)
    try:
        viewer.wait(30)
    except subprocess.TimeoutExpired:
        viewer.kill()
        FAILURES.append("odamot-view --headless --frames did not stop")
    written = sorted(p.name for p in out.glob("*.png"))
    check(len(written) >= 1, f"--headless wrote {written}")
    for name in written:
        check_boxes("headless " + name, read_png(out / name), int(name[:6]))
    print(f"--headless wrote {len(written)} pictures, boxes where TRACKS put them")


def recorded(bin_dir, work):
    """A log of TRACKS and STATUS over a folder of frames, as odamot-overlay takes them."""
    import PIL.Image
    frames_dir = work / "frames"
    frames_dir.mkdir()
    for f in range(FRAMES):
        pixels = np.empty((HEIGHT, WIDTH, 3), np.uint8)
        pixels[:] = BACKGROUND[::-1]  # RGB for PIL
        PIL.Image.fromarray(pixels).save(frames_dir / f"{f:06d}.png")
    log_path = work / "run.lcmlog"
    log = lcm.EventLog(str(log_path), "w", overwrite=True)
    for f in range(FRAMES):
        log.write_event(f * 100000, PREFIX + "TRACKS", tracks_msg(f).encode())
        log.write_event(f * 100000 + 1, PREFIX + "STATUS", status_msg(f, f + 1).encode())
    log.close()
    out = work / "recorded.avi"
    run = subprocess.run([str(bin_dir / "odamot-view"), "--log", str(log_path), "--source", str(frames_dir), "--fps",
                          "10", "--prefix", PREFIX, "--headless", "--out", str(work / "recorded")],
                         stderr=subprocess.PIPE, text=True)
    check(run.returncode == 0, f"odamot-view --log exited {run.returncode}: {run.stderr}")
    written = sorted((work / "recorded").glob("*.png"))
    check(len(written) == FRAMES, f"--log wrote {len(written)} pictures, expected {FRAMES}")
    for path in written:
        check_boxes("recorded " + path.name, read_png(path), int(path.name[:6]))
    video = subprocess.run([str(bin_dir / "odamot-view"), "--log", str(log_path), "--source", str(frames_dir), "--fps",
                            "10", "--prefix", PREFIX, "--headless", "--out", str(out)], stderr=subprocess.PIPE, text=True)
    check(video.returncode == 0 and out.stat().st_size > 1000, f"--out {out.name}: {video.stderr}")
    print(f"--log over {FRAMES} source frames: boxes where the log put them; MJPEG {out.stat().st_size} bytes")


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        return 2
    bin_dir = pathlib.Path(sys.argv[1])
    keep = sys.argv[2] if len(sys.argv) == 3 else None
    display = f":{100 + PID % 400}"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        socket = pathlib.Path(f"/tmp/.X11-unix/X{display[1:]}")
        if not wait_for(socket.exists, 20, f"Xvfb on {display}"):
            return 1
        with tempfile.TemporaryDirectory() as tmp:
            work = pathlib.Path(tmp)
            live_window(bin_dir, work, display, keep)
            headless(bin_dir, work)
            recorded(bin_dir, work)
    finally:
        xvfb.terminate()
        xvfb.wait(10)
    print(f"{'FAILED' if FAILURES else 'passed'}: {len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
