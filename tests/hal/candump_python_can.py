# SPDX-License-Identifier: Apache-2.0
"""python-can's side of tests/hal/test_candump_python_can.sh.

  read LOG          read LOG with python-can's CanutilsLogReader, write every
                    message back as a `candump -L` line from its fields and
                    compare it with LOG's line; prints "frames N mismatches M"
  rewrite IN OUT    every message of IN through CanutilsLogWriter into OUT
  write OUT         a fixed set of messages through CanutilsLogWriter: data,
                    remote, extended and error frames, both directions
"""
import sys

import can


def candump_line(msg):
    """The `candump -L` line of msg (can-utils candump.c and lib.c)."""
    us = round(msg.timestamp * 1e6)
    if msg.is_error_frame:
        ident = "%08X" % 0x20000080
    elif msg.is_extended_id:
        ident = "%08X" % msg.arbitration_id
    else:
        ident = "%03X" % msg.arbitration_id
    if msg.is_remote_frame:
        payload = "R" + (str(msg.dlc) if msg.dlc else "")
    else:
        payload = msg.data.hex().upper()
    return "(%010d.%06d) %s %s#%s" % (us // 1000000, us % 1000000, msg.channel, ident, payload)


def read(path):
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f if line.strip()]
    frames = mismatches = 0
    for msg in can.CanutilsLogReader(path):
        want = lines[frames] if frames < len(lines) else "(no line)"
        got = candump_line(msg)
        if got != want:
            if mismatches == 0:
                print("line %d: python-can read %r as %r" % (frames + 1, want, got))
            mismatches += 1
        frames += 1
    print("frames %d mismatches %d" % (frames, mismatches))
    return 0 if mismatches == 0 and frames == len(lines) else 1


def rewrite(src, dst):
    with can.CanutilsLogWriter(dst) as writer:
        for msg in can.CanutilsLogReader(src):
            writer.on_message_received(msg)
    return 0


def write(dst):
    t0 = 1700000000.123456
    messages = [
        can.Message(timestamp=t0, channel="can0", arbitration_id=0x001, is_extended_id=False,
                    data=bytes.fromhex("FFFFFFFFFFFFFFFC"), is_rx=False),
        can.Message(timestamp=t0 + 0.000544, channel=1, arbitration_id=0x000,
                    is_extended_id=False, data=bytes.fromhex("01FFFF7FFFFF2801"), is_rx=True),
        can.Message(timestamp=t0 + 0.001, channel="can0", arbitration_id=0x001,
                    is_extended_id=False, is_remote_frame=True, dlc=8, is_rx=True),
        can.Message(timestamp=t0 + 0.002, channel="can0", arbitration_id=0x1ABCDEF0,
                    is_extended_id=True, data=b"\xde\xad", is_rx=False),
        can.Message(timestamp=t0 + 0.003, channel="can0", arbitration_id=0x123,
                    is_extended_id=True, is_remote_frame=True, dlc=3, is_rx=False),
        can.Message(timestamp=t0 + 0.004, channel="can0", is_error_frame=True,
                    data=bytes.fromhex("0004000000000000")),
        can.Message(timestamp=t0 + 0.005, arbitration_id=0x7FF, is_extended_id=False, data=b"",
                    is_rx=False),
    ]
    with can.CanutilsLogWriter(dst) as writer:
        for msg in messages:
            writer.on_message_received(msg)
    return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "read":
        return read(argv[2])
    if len(argv) == 4 and argv[1] == "rewrite":
        return rewrite(argv[2], argv[3])
    if len(argv) == 3 and argv[1] == "write":
        return write(argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
