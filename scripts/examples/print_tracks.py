#!/usr/bin/env python3
"""Prints the boxes of every frame the tracker publishes on TRACKS: an example
of reading ODAMOT's messages from Python with `import odamot`.

  .venv/bin/python scripts/examples/print_tracks.py [--url URL] [--prefix P]
      [--all-states] [--frames N] [--timeout S]

For each odamot.track_list_t message, one line

    <sequence> frame <f>: <n> tracks

then one line per track:

    id <id> box <x> <y> <w> <h> score <s>          (TRACKED: the tracker's output)
    id <id> box <x> <y> <w> <h> score <s> lost     (with --all-states: LOST and ENDED too)

Boxes are image pixels (top-left x, y, width, height). It listens until Ctrl-C,
until it has seen --frames distinct frames, or until --timeout seconds pass
without a message; "listening on ..." on stderr says when it is subscribed.

The message classes come from lcmtypes/*.lcm, generated into build/lcmtypes/python
by the build; ./odamot build puts that folder on .venv's path (odamot_lcmtypes.pth),
so `import odamot` works in .venv/bin/python.
"""
import argparse
import os
import select
import sys

import lcm
import odamot

STATE_NAMES = {odamot.track_t.STATE_TRACKED: "", odamot.track_t.STATE_LOST: " lost",
               odamot.track_t.STATE_ENDED: " ended"}
# The nodes' default (odamot::transport::kDefaultLcmUrl): 8 MiB receive buffer, this host only.
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"


def format_tracks(msg, all_states=False):
    """The lines printed for one track_list_t."""
    shown = [t for t in msg.tracks if all_states or t.state == odamot.track_t.STATE_TRACKED]
    lines = [f"{msg.header.sequence} frame {msg.header.frame}: {len(shown)} tracks"]
    for t in shown:
        x, y, w, h = t.box
        lines.append(f"  id {t.id} box {x:.2f} {y:.2f} {w:.2f} {h:.2f} score {t.score:.4f}"
                     f"{STATE_NAMES.get(t.state, f' state {t.state}')}")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--url", default=None, help="LCM URL (default: $LCM_DEFAULT_URL, else " + DEFAULT_URL + ")")
    ap.add_argument("--prefix", default="", help="the run's channel prefix (default: none)")
    ap.add_argument("--all-states", action="store_true", help="also print LOST and ENDED tracks")
    ap.add_argument("--frames", type=int, default=0, help="stop after this many distinct frames (default: never)")
    ap.add_argument("--timeout", type=float, default=0, help="stop after this many seconds without a message")
    args = ap.parse_args()

    url = args.url or os.environ.get("LCM_DEFAULT_URL") or DEFAULT_URL
    lc = lcm.LCM(url)
    channel = args.prefix + "TRACKS"
    seen = set()

    def on_tracks(_channel, data):
        try:
            msg = odamot.track_list_t.decode(data)
        except ValueError as e:  # another type on the channel: say so and go on, as the nodes do
            print(f"print_tracks: {channel}: not a track_list_t ({e})", file=sys.stderr)
            return
        print("\n".join(format_tracks(msg, args.all_states)), flush=True)
        seen.add((msg.header.sequence, msg.header.frame))

    lc.subscribe(channel, on_tracks)
    print(f"print_tracks: listening on {channel} at {url}", file=sys.stderr, flush=True)
    try:
        while not args.frames or len(seen) < args.frames:
            ready, _, _ = select.select([lc.fileno()], [], [], args.timeout or None)
            if not ready:
                print(f"print_tracks: no message for {args.timeout:g} s; {len(seen)} frames seen", file=sys.stderr)
                return 1
            lc.handle()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
