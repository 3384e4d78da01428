#!/usr/bin/env python3
"""Compares two screenshots of the animation page, with nothing but the standard library.

Usage: png_stats.py FIRST.png SECOND.png
Prints one JSON line: each image's size, share of pixels that are not background white and
number of distinct colours, and the share of pixels that differ between the two. Exits 1 when
either image is blank (almost all one colour) or when the two are the same picture.
"""
import json
import struct
import sys
import zlib


def read_png(path):
    """Width, height and rows of (r, g, b) tuples of an 8-bit, non-interlaced PNG."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise SystemExit(f'{path}: not a PNG file')
    pos, idat, header = 8, b'', None
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b'IHDR':
            header = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or interlace or colour not in (2, 6):
        raise SystemExit(f'{path}: unsupported PNG (depth {depth}, colour type {colour})')
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def stats(rows):
    pixels = [p for row in rows for p in row]
    ink = sum(1 for p in pixels if p != (255, 255, 255)) / len(pixels)
    return {'ink': round(ink, 4), 'colours': len(set(pixels))}


def main():
    first, second = sys.argv[1], sys.argv[2]
    w1, h1, a = read_png(first)
    w2, h2, b = read_png(second)
    s1, s2 = stats(a), stats(b)
    differ = 0
    if (w1, h1) == (w2, h2):
        differ = sum(1 for ra, rb in zip(a, b) for pa, pb in zip(ra, rb) if pa != pb) / (w1 * h1)
    print(json.dumps({'size': [w1, h1], 'first': s1, 'second': s2, 'differ': round(differ, 4)}))
    blank = [p for p, s in ((first, s1), (second, s2)) if s['ink'] < 0.02 or s['colours'] < 16]
    if blank:
        print(f'blank screenshot: {", ".join(blank)}', file=sys.stderr)
        return 1
    if differ < 0.002:
        print(f'{first} and {second} show the same picture', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
