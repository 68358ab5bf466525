#!/usr/bin/env python3
"""Draws a batch result's final coil in three orthogonal views as a PNG
(standard library only): python3 scripts/plot_coil.py RESULT.json OUT.png [--sphere-mm D]"""
import json
import math
import struct
import sys
import zlib


def write_png(path, width, height, pixels):
    raw = b"".join(b"\x00" + bytes(pixels[y * width * 3:(y + 1) * width * 3]) for y in range(height))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main():
    args = sys.argv[1:]
    sphere = None
    if "--sphere-mm" in args:
        i = args.index("--sphere-mm")
        sphere = float(args[i + 1])
        del args[i:i + 2]
    result, out = args
    nodes = [[1e3 * c for c in x] for x in json.load(open(result))["nodes_m"]]
    size, views = 300, [(0, 1, "xy"), (0, 2, "xz"), (1, 2, "yz")]
    width, height = size * len(views), size
    pixels = bytearray([255] * width * height * 3)
    span = max(max(abs(c) for x in nodes for c in x), (sphere or 0) / 2) * 1.1

    def put(px, py, color):
        if 0 <= px < width and 0 <= py < height:
            k = 3 * (py * width + px)
            pixels[k:k + 3] = bytes(color)

    for v, (a, b, _) in enumerate(views):
        to_px = lambda p, q: (int(v * size + (p / span + 1) * size / 2), int((1 - q / span) * size / 2))
        if sphere:
            for t in range(2000):
                ang = 2 * math.pi * t / 2000
                put(*to_px(sphere / 2 * math.cos(ang), sphere / 2 * math.sin(ang)), (150, 150, 150))
        for p, q in zip(nodes, nodes[1:]):
            steps = 20
            for s in range(steps + 1):
                f = s / steps
                x, y = to_px(p[a] + f * (q[a] - p[a]), p[b] + f * (q[b] - p[b]))
                for dx in (-1, 0, 1):
                    for dy in (-1, 0, 1):
                        put(x + dx, y + dy, (20, 60, 200))
        for y in range(height):
            put(v * size, y, (0, 0, 0))
    write_png(out, width, height, pixels)


if __name__ == "__main__":
    main()
