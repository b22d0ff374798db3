#!/usr/bin/env python3
"""Publish an image file as odamot.image_t messages, to check a subscriber or lcm-spy.

Usage: .venv/bin/python scripts/publish_image.py IMAGE [--channel IMAGE] [--rate 10]
       [--count 50] [--url udpm://...] [--sequence demo] [--dedicated]
The PNG/JPEG bytes are sent as they are in the file (ENCODING_PNG / ENCODING_JPEG).
--dedicated publishes on IMAGE's own bus, as the launch profiles put it
(dedicated_channels: the URL's group at its port + 1, transport::dedicatedPortOffset);
nodes started with --dedicated-channels IMAGE,... listen there, not on the URL itself.
"""
import argparse
import os
import pathlib
import re
import struct
import sys
import time

import lcm
from odamot import header_t, image_t


def image_size(data: bytes, path: str):
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        width, height = struct.unpack(">II", data[16:24])
        return image_t.ENCODING_PNG, width, height
    if data[:2] == b"\xff\xd8":
        i = 2
        while i + 9 < len(data):
            marker, length = data[i + 1], struct.unpack(">H", data[i + 2:i + 4])[0]
            if marker in (0xC0, 0xC1, 0xC2):
                height, width = struct.unpack(">HH", data[i + 5:i + 9])
                return image_t.ENCODING_JPEG, width, height
            i += 2 + length
    sys.exit(f"{path}: not a PNG or JPEG file")


# The port offset of IMAGE's own bus: transport::dedicatedPortOffset("IMAGE").
IMAGE_PORT_OFFSET = 1
# LCM's own default URL, as lcm.LCM() takes it without LCM_DEFAULT_URL.
LCM_DEFAULT = "udpm://239.255.76.67:7667?ttl=0"


def dedicated_url(url):
    """`url` (udpm://GROUP:PORT[?options]) with the port of IMAGE's own bus."""
    m = re.fullmatch(r"(udpm://[^:/?]+:)(\d{1,5})(\?.*)?", url)
    if not m:
        sys.exit(f"--dedicated needs a udpm://GROUP:PORT URL to derive IMAGE's port from, got '{url}'")
    port = int(m.group(2)) + IMAGE_PORT_OFFSET
    if port > 65535:
        sys.exit(f"--dedicated: port {m.group(2)} + {IMAGE_PORT_OFFSET} is beyond 65535 (URL '{url}')")
    return f"{m.group(1)}{port}{m.group(3) or ''}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("image")
    ap.add_argument("--channel", default="IMAGE")
    ap.add_argument("--rate", type=float, default=10.0, help="messages per second")
    ap.add_argument("--count", type=int, default=50)
    ap.add_argument("--sequence", default="publish_image")
    ap.add_argument("--url", default=None, help="LCM URL (default: LCM_DEFAULT_URL or LCM's default)")
    ap.add_argument("--dedicated", action="store_true",
                    help="publish on IMAGE's own bus (the URL's port + 1), for nodes run with dedicated channels")
    args = ap.parse_args()
    if args.dedicated:
        args.url = dedicated_url(args.url or os.environ.get("LCM_DEFAULT_URL") or LCM_DEFAULT)

    path = pathlib.Path(args.image)
    if not path.is_file():
        sys.exit(f"{path}: no such file")
    data = path.read_bytes()
    encoding, width, height = image_size(data, str(path))
    lc = lcm.LCM(args.url) if args.url else lcm.LCM()
    for frame in range(args.count):
        msg = image_t()
        msg.header = header_t()
        msg.header.utime = int(round(frame * 1e6 / args.rate))
        msg.header.sequence = args.sequence
        msg.header.frame = frame
        msg.width, msg.height, msg.encoding = width, height, encoding
        msg.data = data
        msg.size = len(data)
        lc.publish(args.channel, msg.encode())
        time.sleep(1.0 / args.rate)


if __name__ == "__main__":
    main()
