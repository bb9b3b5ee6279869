"""A tiny reader for 8-bit grayscale PNGs (colour type 0, bit depth 8, not
interlaced), such as tests/data/astronaut.png: zlib, struct and the five
row filters, so that the tests need nothing beyond numpy."""

import struct
import zlib

import numpy as np


def read_gray8(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if zlib.crc32(kind + body) != struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]:
            raise ValueError(f"{path}: bad CRC in {kind!r}")
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if (depth, colour, interlace) != (8, 0, 0):
        raise ValueError(f"{path}: not an 8-bit grayscale non-interlaced PNG")
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    raw = raw.reshape(height, width + 1)
    out = np.zeros((height, width), dtype=np.uint8)
    prev = np.zeros(width, dtype=np.int32)
    for y in range(height):
        kind, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        if kind == 0:
            cur = row
        elif kind == 1:    # Sub: a running sum mod 256
            cur = np.cumsum(row) & 255
        elif kind == 2:    # Up
            cur = (row + prev) & 255
        elif kind in (3, 4):  # Average, Paeth: sequential along the row
            cur = np.zeros(width, dtype=np.int32)
            left = 0
            for x in range(width):
                up = int(prev[x])
                if kind == 3:
                    pred = (left + up) // 2
                else:
                    ul = int(prev[x - 1]) if x > 0 else 0
                    p = left + up - ul
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
                left = (int(row[x]) + pred) & 255
                cur[x] = left
        else:
            raise ValueError(f"{path}: bad filter {kind} on row {y}")
        out[y] = cur
        prev = cur
    return out
