#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""A host for the PIL image over its USART1 link (hal/can_link.h), for the
image tests: starts QEMU (netduinoplus2, -icount shift=0, -no-reboot) with a
profile file in flash, collects what the image says, and optionally sends a
CRASH. Prints one line per message (TEXT ..., FRAME id data, DONE ...) and
"EXIT status" when QEMU ended by itself within the time allowed.

Usage: pil_link.py IMAGE PROFILE_BIN|- [--crash] [--ticks N] [--wait S]
"""
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time

SOF = 0xA5
KINDS = {1: "FRAME", 2: "TICK", 3: "DONE", 4: "TEXT", 5: "CRASH"}


def crc16(data, crc=0xFFFF):
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def encode(kind, payload=b""):
    body = bytes([kind, len(payload)]) + payload
    return bytes([SOF]) + body + struct.pack("<H", crc16(body))


def messages(buf):
    """Complete messages at the start of buf; the rest."""
    out = []
    while True:
        i = buf.find(bytes([SOF]))
        if i < 0:
            return out, b""
        buf = buf[i:]
        if len(buf) < 3 or len(buf) < 5 + buf[2]:
            return out, buf
        n = buf[2]
        body, crc = buf[1:3 + n], struct.unpack("<H", buf[3 + n:5 + n])[0]
        if crc16(body) == crc:
            out.append((body[0], body[2:]))
            buf = buf[5 + n:]
        else:
            buf = buf[1:]


def main():
    image, profile = sys.argv[1], sys.argv[2]
    crash = "--crash" in sys.argv
    ticks = int(sys.argv[sys.argv.index("--ticks") + 1]) if "--ticks" in sys.argv else 0
    wait = float(sys.argv[sys.argv.index("--wait") + 1]) if "--wait" in sys.argv else 10.0
    d = tempfile.mkdtemp(prefix="pil-test.")
    path = os.path.join(d, "usart1")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    srv.bind(path)
    srv.listen(1)
    cmd = ["qemu-system-arm", "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
           "-serial", "unix:" + path, "-kernel", image, "-icount", "shift=0", "-no-reboot"]
    if profile != "-":
        cmd += ["-device", f"loader,file={profile},addr=0x080E0000"]
    q = subprocess.Popen(cmd, stdin=subprocess.DEVNULL)
    srv.settimeout(wait)
    conn, _ = srv.accept()
    conn.settimeout(0.2)
    buf, ready, sent_crash, tick, finished = b"", False, False, 0, False
    until = time.monotonic() + wait
    while time.monotonic() < until and not finished:
        try:
            chunk = conn.recv(4096)
            if not chunk:
                break
            buf += chunk
        except socket.timeout:
            pass
        msgs, buf = messages(buf)
        for kind, p in msgs:
            name = KINDS.get(kind, str(kind))
            if kind == 4:
                text = p.decode("ascii", "replace")
                print("TEXT", text, flush=True)
                ready = ready or text == "ankle-stm32-pil: ready"
                finished = finished or text.startswith("not started")
            elif kind == 1:
                word, dlc = struct.unpack("<IB", p[:5])
                print("FRAME %03x %s" % (word & 0x1FFFFFFF, p[5:5 + dlc].hex()), flush=True)
            elif kind == 3:
                t, counts, mode = struct.unpack("<IIB", p[:9])
                print("DONE", t, counts, mode, flush=True)
                finished = t == ticks and not crash
                if tick < ticks:
                    tick += 1
                    conn.sendall(encode(2, struct.pack("<IB", tick, 1 if tick == 2 else 0)))
            else:
                print(name, p.hex(), flush=True)
        if ready and ticks and tick == 0:
            tick = 1
            conn.sendall(encode(2, struct.pack("<IB", 1, 0)))
        if ready and crash and not sent_crash and tick >= ticks:
            sent_crash = True
            conn.sendall(encode(5))
        if q.poll() is not None:
            break
    try:
        rest = conn.recv(4096)
        for kind, p in messages(buf + rest)[0]:
            if kind == 4:
                print("TEXT", p.decode("ascii", "replace"), flush=True)
    except (socket.timeout, OSError):
        pass
    try:
        q.wait(timeout=2)
        print("EXIT", q.returncode)
    except subprocess.TimeoutExpired:
        q.terminate()
        q.wait()
    os.unlink(path)
    os.rmdir(d)


main()
