"""scripts/publish_image.py and the dedicated IMAGE bus, with a real odamot-features
(config/fast.yaml) over real udpm: the node, started with --dedicated-channels
IMAGE,FEATURES,FLOW, processes no image the script publishes on the run's own URL,
and processes those it publishes with --dedicated (the port the C++ transport
derives, transport::dedicatedPortOffset).

usage: publish_image_test.py REPO_ROOT BIN_DIR
"""
import os
import pathlib
import select
import signal
import subprocess
import sys
import time

import lcm
from odamot import module_status_t


def main():
    root, bin_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    port = 20000 + (os.getpid() % 1200) * 10  # below the ephemeral ports (32768), as bench_set.py
    url = f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=8388608"
    prefix = f"pubimg{os.getpid()}_"
    image = root / "docs" / "images" / "demo-vtest-150.png"
    node = subprocess.Popen([str(bin_dir / "odamot-features"), "--config", str(root / "config" / "fast.yaml"),
                             "--lcm-url", url, "--prefix", prefix, "--dedicated-channels", "IMAGE,FEATURES,FLOW",
                             "--delivery", "newest"], stderr=subprocess.PIPE, text=True)
    status = {}
    bus = lcm.LCM(url)

    def on_status(_, data):
        msg = module_status_t.decode(data)
        if msg.module == "features":
            status["last"] = msg

    bus.subscribe(prefix + "STATUS", on_status)

    def wait_for(condition, seconds):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and node.poll() is None:
            if select.select([bus.fileno()], [], [], 0.1)[0]:
                bus.handle()
            if condition():
                return True
        return condition()

    def publish(*extra):
        subprocess.run([sys.executable, str(root / "scripts" / "publish_image.py"), str(image), "--channel",
                        prefix + "IMAGE", "--url", url, "--count", "3", "--rate", "20", *extra], check=True)

    failures = []
    try:
        if not wait_for(lambda: "last" in status and status["last"].state == module_status_t.STATE_RUNNING, 60):
            failures.append("the features node did not report RUNNING on STATUS")
        else:
            publish()
            wait_for(lambda: False, 3)  # heartbeats for 3 s
            if status["last"].frames_processed != 0:
                failures.append(f"images on the run's URL reached a node with IMAGE on its own bus "
                                f"({status['last'].frames_processed} processed)")
            publish("--dedicated")
            if not wait_for(lambda: status["last"].frames_processed >= 1, 30):
                failures.append("no image published with --dedicated was processed "
                                f"(last status: {status['last'].frames_processed} processed, "
                                f"{status['last'].errors} errors, '{status['last'].last_error}')")
    finally:
        node.send_signal(signal.SIGINT)
        try:
            _, err = node.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            node.kill()
            _, err = node.communicate()
    for f in failures:
        print("FAIL: " + f)
    if failures:
        print(err[-3000:])
        return 1
    print(f"publish_image: ok (features processed {status['last'].frames_processed} images from --dedicated, "
          "none from the run's URL)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
