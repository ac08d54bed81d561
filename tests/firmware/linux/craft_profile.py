#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Write hostile profile files for the reload tests.

  craft_profile.py escapes OUT    scalars whose escapes expand when decoded
                                  (2 input bytes -> 3 UTF-8 bytes), in total far
                                  beyond the loader's arena, in a file under its
                                  size limit, with a valid checksum line (an
                                  attacker can compute one): it reaches the parser
  craft_profile.py invalid OUT    a signed file that is no profile
  craft_profile.py huge OUT       a 100 MB file
  craft_profile.py truncated IN OUT
                                  IN cut inside the digits of its last
                                  angle_max_deg (what a half-written copy
                                  leaves: without a checksum it parses as a
                                  profile with other limits)
"""
import sys
import zlib

LIMIT_BYTES = 64 * 1024


def signed(body: bytes) -> bytes:
    """body with the loader's checksum line (zlib CRC-32 of every byte before it)."""
    return body + b"# crc32: %08x\n" % zlib.crc32(body)


def escapes() -> bytes:
    item = '"' + "\\L" * 85 + '"'  # 170 bytes in, 255 bytes decoded
    n = (LIMIT_BYTES - 64) // (len(item) + 2)
    text = "format: 1\nx: [" + ", ".join([item] * n) + "]\n"
    data = signed(text.encode())
    assert len(data) <= LIMIT_BYTES
    return data


def truncated(src: str) -> bytes:
    data = open(src, "rb").read()
    key = b"angle_max_deg: "
    at = data.rindex(key) + len(key)
    assert data[at : at + 2].isdigit(), "the last angle_max_deg needs two digits"
    return data[: at + 1]


def main() -> int:
    kind, out = sys.argv[1], sys.argv[-1]
    if kind == "escapes":
        data = escapes()
    elif kind == "invalid":
        data = signed(b'format: 1\nname: "x"\n')
    elif kind == "truncated":
        data = truncated(sys.argv[2])
    elif kind == "huge":
        data = None
    else:
        print(f"craft_profile.py: unknown kind {kind}", file=sys.stderr)
        return 2
    with open(out, "wb") as f:
        if data is None:
            f.truncate(100 * 1024 * 1024)
        else:
            f.write(data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
