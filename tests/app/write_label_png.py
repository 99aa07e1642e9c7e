"""Writes a painted-labels file as the workbench saves one: a 16-bit grey PNG of 176 x 144 label
ids, class 2 in the 20 x 10 block x 40..59, y 30..39, 0 elsewhere (used by the tofcli scripts).
Usage: write_label_png.py OUT.png"""
import struct
import sys
import zlib

w, h = 176, 144
rows = b"".join(b"\0" + b"".join(struct.pack(">H", 2 if 40 <= x < 60 and 30 <= y < 40 else 0) for x in range(w)) for y in range(h))


def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)


with open(sys.argv[1], "wb") as out:
    out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
