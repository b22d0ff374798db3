#!/usr/bin/env python3
"""Publish an image file as odamot.image_t messages, to check a subscriber or lcm-spy.

Usage: .venv/bin/python scripts/publish_image.py IMAGE [--channel IMAGE] [--rate 10]
       [--count 50] [--url udpm://...] [--sequence demo]
The PNG/JPEG bytes are sent as they are in the file (ENCODING_PNG / ENCODING_JPEG).
"""
import argparse
import pathlib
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("image")
    ap.add_argument("--channel", default="IMAGE")
    ap.add_argument("--rate", type=float, default=10.0, help="messages per second")
    ap.add_argument("--count", type=int, default=50)
    ap.add_argument("--sequence", default="publish_image")
    ap.add_argument("--url", default=None, help="LCM URL (default: LCM_DEFAULT_URL or LCM's default)")
    args = ap.parse_args()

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
