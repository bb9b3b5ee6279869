"""8-bit PNGs for the tests, with zlib, struct and numpy alone: read() of
a non-interlaced gray, gray and alpha, RGB or RGBA file (colour types 0, 4,
2, 6; such as tests/data/astronaut.png and tests/data/hostile/rgb8.png),
the five row filters undone; write() of an array of one of those shapes,
rows unfiltered."""

import struct
import zlib

import numpy as np

# PNG colour type: channels.
CHANNELS = {0: 1, 4: 2, 2: 3, 6: 4}
SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunks(path, data):
    pos = len(SIGNATURE)
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if zlib.crc32(kind + body) != crc:
            raise ValueError(f"{path}: bad CRC in {kind!r}")
        yield kind, body
        if kind == b"IEND":
            return
        pos += 12 + length


def _unfilter(path, raw, height, row_bytes, bpp):
    """The rows of the inflated data, each filter undone (bpp: bytes a pixel,
    the distance to the byte a filter calls 'left')."""
    raw = raw.reshape(height, row_bytes + 1)
    out = np.zeros((height, row_bytes), dtype=np.uint8)
    prev = np.zeros(row_bytes, dtype=np.int32)
    for y in range(height):
        kind, row = raw[y, 0], raw[y, 1:].astype(np.int32)
        if kind == 0:
            cur = row
        elif kind == 1:    # Sub: a running sum mod 256 in each byte of a pixel
            cur = row.reshape(-1, bpp).cumsum(axis=0).reshape(-1) & 255
        elif kind == 2:    # Up
            cur = (row + prev) & 255
        elif kind in (3, 4):  # Average, Paeth: sequential along the row
            cur = np.zeros(row_bytes, dtype=np.int32)
            for x in range(row_bytes):
                left = int(cur[x - bpp]) if x >= bpp else 0
                up = int(prev[x])
                if kind == 3:
                    pred = (left + up) // 2
                else:
                    ul = int(prev[x - bpp]) if x >= bpp else 0
                    p = left + up - ul
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
                cur[x] = (int(row[x]) + pred) & 255
        else:
            raise ValueError(f"{path}: bad filter {kind} on row {y}")
        out[y] = cur
        prev = cur
    return out


def read(path):
    """The pixels of an 8-bit non-interlaced PNG: (height, width) for gray,
    else (height, width, channels)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != SIGNATURE:
        raise ValueError(f"{path}: not a PNG")
    header, idat = None, []
    for kind, body in _chunks(path, data):
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in CHANNELS or interlace != 0:
        raise ValueError(f"{path}: not an 8-bit non-interlaced gray, gray-alpha, RGB or RGBA "
                         "PNG")
    channels = CHANNELS[colour]
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    rows = _unfilter(path, raw, height, width * channels, channels)
    return rows.reshape(height, width) if channels == 1 else rows.reshape(height, width,
                                                                          channels)


def read_gray8(path):
    """read() of a gray PNG, refusing any other."""
    image = read(path)
    if image.ndim != 2:
        raise ValueError(f"{path}: not a gray PNG")
    return image


def _chunk(kind, body):
    return (struct.pack(">I", len(body)) + kind + body
            + struct.pack(">I", zlib.crc32(kind + body)))


def write(path, image):
    """Write a uint8 array of shape (height, width) or (height, width, C),
    C in 1..4, as an 8-bit PNG of the matching colour type."""
    a = np.asarray(image)
    if a.dtype != np.uint8:
        raise ValueError("write() takes uint8 arrays")
    if a.ndim == 2:
        a = a[:, :, None]
    height, width, channels = a.shape
    colour = {c: t for t, c in CHANNELS.items()}[channels]
    rows = np.concatenate([np.zeros((height, 1), dtype=np.uint8),
                           np.ascontiguousarray(a).reshape(height, width * channels)], axis=1)
    with open(path, "wb") as f:
        f.write(SIGNATURE)
        f.write(_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0)))
        f.write(_chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)))
        f.write(_chunk(b"IEND", b""))
