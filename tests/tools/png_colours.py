#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""png_colours.py FILE.png RRGGBB...: the image's width and height, then for
each colour the number of pixels within 24 of it in every channel (Pillow,
Debian's python3-pil)."""
import sys

from PIL import Image


def main():
    img = Image.open(sys.argv[1]).convert("RGB")
    targets = [tuple(int(c[i:i + 2], 16) for i in (0, 2, 4)) for c in sys.argv[2:]]
    counts = [0] * len(targets)
    for n, px in img.getcolors(maxcolors=1 << 24):
        for k, t in enumerate(targets):
            if all(abs(px[i] - t[i]) <= 24 for i in range(3)):
                counts[k] += n
    print(img.width, img.height, *counts)


main()
