#!/usr/bin/env python3
"""Writes scenes/images/test_pattern.png, the ground image of scenes/image.yaml and the tests.

320 x 240 gray pixels (16 m x 12 m at the scene's 5 cm per pixel): 16-px checker cells of
pseudo-random gray (a fixed linear congruential sequence, so the file is the same on every
run: corners of every size for the tracker, no period shorter than the image), and one
marker the tests find: a white 24 x 24 px square (columns 248..271, rows 40..63, centre at
pixel (259.5, 51.5)) inside a black 4-px frame. Standard library only (zlib, struct).

  python3 scenes/images/make_test_pattern.py   # rewrites the PNG next to this script
"""
import os
import struct
import zlib

WIDTH, HEIGHT, CELL = 320, 240, 16
MARKER = (248, 40, 24)  # left column, top row, side [px]
FRAME = 4


def cell_grays():
    state = 12345
    grays = {}
    for row in range(HEIGHT // CELL):
        for col in range(WIDTH // CELL):
            state = (1103515245 * state + 12345) % 2**31
            grays[(row, col)] = 40 + (state >> 8) % 176  # 40..215
    return grays


def pixels():
    grays = cell_grays()
    mx, my, side = MARKER
    rows = []
    for y in range(HEIGHT):
        row = bytearray()
        for x in range(WIDTH):
            g = grays[(y // CELL, x // CELL)]
            if mx - FRAME <= x < mx + side + FRAME and my - FRAME <= y < my + side + FRAME:
                g = 255 if (mx <= x < mx + side and my <= y < my + side) else 0
            row.append(g)
        rows.append(bytes(row))
    return rows


def png(rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + r for r in rows)  # filter type 0 on every row
    header = struct.pack(">IIBBBBB", WIDTH, HEIGHT, 8, 0, 0, 0, 0)  # 8-bit gray
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


if __name__ == "__main__":
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "test_pattern.png")
    with open(out, "wb") as f:
        f.write(png(pixels()))
    print(out)
