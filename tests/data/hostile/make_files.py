#!/usr/bin/env python3
"""Writes the small image files in this folder (and the image fuzzer's seeds
in fuzz/corpus/image/): valid files of each accepted format and variant, and
the hostile ones the loader must refuse. Needs python3 and, for the JPEGs,
cjpeg (Debian's libjpeg-turbo-progs). Run from the repository's top:
python3 tests/data/hostile/make_files.py"""
import os, shutil, struct, subprocess, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SEEDS = os.path.join(HERE, '..', '..', '..', 'fuzz', 'corpus', 'image')


def pattern(w, h, channels, depth=8, seed=1):
    """A smooth pattern with some detail, as rows of samples."""
    top = (1 << depth) - 1
    rows = []
    for y in range(h):
        row = []
        for x in range(w):
            for c in range(channels):
                v = (x * 37 + y * 23 + c * 71 + seed * 13 + (x * y) % 17) % 256
                row.append(v * top // 255)
        rows.append(row)
    return rows


# ---- PNG --------------------------------------------------------------------

def chunk(kind, data):
    body = kind + data
    return struct.pack('>I', len(data)) + body + struct.pack('>I', zlib.crc32(body) & 0xffffffff)


def pack_row(row, depth):
    if depth == 16:
        return b''.join(struct.pack('>H', v) for v in row)
    if depth == 8:
        return bytes(row)
    out, acc, bits = bytearray(), 0, 0
    for v in row:
        acc = acc << depth | v
        bits += depth
        if bits == 8:
            out.append(acc)
            acc, bits = 0, 0
    if bits:
        out.append(acc << (8 - bits))
    return bytes(out)


ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]


def png(w, h, color, depth, rows, interlace=False, extra=b'', idat_pieces=1, filt=1):
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[color]
    raw = bytearray()
    passes = ADAM7 if interlace else [(0, 0, 1, 1)]
    for x0, y0, dx, dy in passes:
        for y in range(y0, h, dy):
            sub = []
            for x in range(x0, w, dx):
                sub.extend(rows[y][x * channels:(x + 1) * channels])
            if not sub:
                continue
            line = pack_row(sub, depth)
            if filt == 1:  # Sub, so that the decoder's filters run
                bpp = max(1, channels * depth // 8)
                line = bytes(line[i] if i < bpp else (line[i] - line[i - bpp]) & 255
                             for i in range(len(line)))
            raw += bytes([filt]) + line
    z = zlib.compress(bytes(raw), 9)
    ihdr = struct.pack('>IIBBBBB', w, h, depth, color, 0, 0, 1 if interlace else 0)
    out = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + extra
    step = -(-len(z) // idat_pieces)
    for i in range(0, len(z), step):
        out += chunk(b'IDAT', z[i:i + step])
    return out + chunk(b'IEND', b'')


# ---- BMP --------------------------------------------------------------------

def bmp(w, h, bpp, top_down=False, header=40, masks=None, palette=None, alpha_mask=0):
    """An uncompressed BMP (BI_BITFIELDS when masks are given)."""
    stride = (w * bpp + 31) // 32 * 4
    if bpp <= 8:
        colors = palette if palette is not None else 1 << bpp
        pal = b''.join(bytes([(i * 53) % 256, (i * 97) % 256, (i * 11) % 256, 0])
                       for i in range(colors))
    else:
        pal = b''
    compress = 3 if masks else 0
    hdr = struct.pack('<IiiHHIIiiII', header, w, -h if top_down else h, 1, bpp, compress,
                      stride * h, 2835, 2835, len(pal) // 4, 0)
    if header == 40 and masks:
        hdr += struct.pack('<III', *masks)
    elif header in (108, 124):
        m = masks or (0, 0, 0)
        hdr += struct.pack('<IIII', m[0], m[1], m[2], alpha_mask) + b'BGRs' + bytes(36 + 12)
        if header == 124:
            hdr += bytes(16)
    data = bytearray()
    for y in range(h):
        row = bytearray()
        if bpp <= 8:
            idx = [((x * 3 + y * 5) % (palette or (1 << bpp))) for x in range(w)]
            row = bytearray(pack_row(idx, bpp))
        elif bpp == 24:
            for x in range(w):
                row += bytes([(x * 9) % 256, (y * 17) % 256, (x * y) % 256])
        elif bpp == 16:
            for x in range(w):
                row += struct.pack('<H', (x * 1000 + y * 77) & 0xffff)
        else:
            for x in range(w):
                row += bytes([(x * 9) % 256, (y * 17) % 256, (x * y) % 256, 255])
        row += bytes(stride - len(row))
        data += row
    offset = 14 + len(hdr) + len(pal)
    return b'BM' + struct.pack('<IHHI', offset + len(data), 0, 0, offset) + hdr + pal + bytes(data)


def pnm(magic, w, h, rows, comment=False):
    head = b'%s\n%s%d %d\n255\n' % (magic, b'# made by make_files.py\n' if comment else b'', w, h)
    return head + b''.join(bytes(r) for r in rows)


def jpeg(w, h, channels, *options):
    rows = pattern(w, h, channels, seed=3)
    src = pnm(b'P6' if channels == 3 else b'P5', w, h, rows)
    with tempfile.NamedTemporaryFile(suffix='.pnm') as f:
        f.write(src)
        f.flush()
        return subprocess.run(['cjpeg', *options, f.name], check=True, capture_output=True).stdout


def main():
    files = {}
    # valid: every accepted format and its variants
    files['gray8.png'] = png(13, 7, 0, 8, pattern(13, 7, 1))
    files['gray1.png'] = png(13, 7, 0, 1, pattern(13, 7, 1, 1))
    files['gray16.png'] = png(9, 5, 0, 16, pattern(9, 5, 1, 16))
    files['gray_alpha8.png'] = png(9, 5, 4, 8, pattern(9, 5, 2))
    files['rgb8.png'] = png(11, 6, 2, 8, pattern(11, 6, 3))
    files['rgba8.png'] = png(11, 6, 6, 8, pattern(11, 6, 4))
    files['rgba16.png'] = png(7, 5, 6, 16, pattern(7, 5, 4, 16))
    files['palette4.png'] = png(13, 7, 3, 4, pattern(13, 7, 1, 4),
                                extra=chunk(b'PLTE', bytes(range(48))) + chunk(b'tRNS', bytes([0, 128, 255])))
    files['interlaced.png'] = png(13, 11, 2, 8, pattern(13, 11, 3), interlace=True)
    files['interlaced2.png'] = png(5, 3, 0, 2, pattern(5, 3, 1, 2), interlace=True)
    files['trns_gray.png'] = png(9, 5, 0, 8, pattern(9, 5, 1), extra=chunk(b'tRNS', b'\x00\x10'))
    files['split_idat.png'] = png(16, 16, 2, 8, pattern(16, 16, 3), idat_pieces=4,
                                  extra=chunk(b'tEXt', b'Comment\x00split image data'))
    files['baseline.jpg'] = jpeg(21, 13, 3)
    files['gray.jpg'] = jpeg(17, 9, 1)
    files['progressive.jpg'] = jpeg(21, 13, 3, '-progressive')
    files['progressive_gray.jpg'] = jpeg(19, 11, 1, '-progressive')
    files['restart.jpg'] = jpeg(40, 24, 3, '-restart', '1B')
    files['444.jpg'] = jpeg(16, 8, 3, '-sample', '1x1', '-optimize')
    files['pal1.bmp'] = bmp(13, 5, 1)
    files['pal4.bmp'] = bmp(13, 5, 4, palette=12)
    files['pal8.bmp'] = bmp(7, 5, 8, palette=40)
    files['rgb16.bmp'] = bmp(7, 5, 16)
    files['rgb24.bmp'] = bmp(7, 5, 24)
    files['top_down24.bmp'] = bmp(7, 5, 24, top_down=True)
    files['rgb32.bmp'] = bmp(5, 4, 32)
    files['fields565.bmp'] = bmp(7, 5, 16, masks=(0xF800, 0x07E0, 0x001F))
    files['v5_32.bmp'] = bmp(5, 4, 32, header=124, masks=(0xFF0000, 0xFF00, 0xFF), alpha_mask=0xFF000000)
    files['gray.pgm'] = pnm(b'P5', 13, 7, pattern(13, 7, 1))
    files['comment.pgm'] = pnm(b'P5', 5, 3, pattern(5, 3, 1), comment=True)
    files['rgb.ppm'] = pnm(b'P6', 7, 5, pattern(7, 5, 3))

    # hostile: the reviewer's reproducers and their kin
    files['hang.hdr'] = b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n\x02\x02\x00\x08'
    base = files['gray.jpg']
    dht = base.index(b'\xff\xdb')  # before the tables and the frame: stbi_info reads it
    counts = bytes([0xff] * 16)  # 16 counts of 255: 4080 codes, stb's tables hold 257
    files['dht_overflow.jpg'] = (base[:dht] + b'\xff\xc4' + struct.pack('>H', 2 + 17 + 4080) + b'\x00' +
                                 counts + bytes(4080) + base[dht:])
    files['header_only.bmp'] = bmp(64, 64, 24)[:54]
    files['header_only.gif'] = b'GIF89a\x40\x00\x40\x00\x80\x00\x00' + bytes(6) + b'\xff\xff\xff,' + \
        struct.pack('<HHHHB', 0, 0, 64, 64, 0) + b'\x02'
    files['header_only.tga'] = struct.pack('<BBBHHBHHHHBB', 0, 0, 2, 0, 0, 0, 0, 0, 64, 64, 24, 0)
    files['header_only.psd'] = b'8BPS\x00\x01' + bytes(6) + struct.pack('>HIIHH', 3, 64, 64, 8, 3) + bytes(12)
    files['zero_height.pgm'] = b'P5\n20 0\n255\n'
    files['zero_width.png'] = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 0, 16, 8, 0, 0, 0, 0)) +
                               chunk(b'IDAT', zlib.compress(bytes(16))) + chunk(b'IEND', b''))
    files['sixteen_bit.ppm'] = b'P6\n2 1\n65535\n' + bytes(12)
    ihdr = struct.pack('>IIBBBBB', 8192, 8192, 8, 2, 0, 0, 0)
    files['header_only.png'] = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + chunk(b'IEND', b'')
    # declares 4x4 gray, inflates to 64 KiB: stb_image would grow its buffer to fit
    files['zlib_bomb.png'] = (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 4, 4, 8, 0, 0, 0, 0)) +
                              chunk(b'IDAT', zlib.compress(bytes(65536), 9)) + chunk(b'IEND', b''))
    files['rle8.bmp'] = bmp(7, 5, 8, palette=4)[:30] + struct.pack('<I', 1) + bmp(7, 5, 8, palette=4)[34:]

    for name, data in files.items():
        with open(os.path.join(HERE, name), 'wb') as f:
            f.write(data)
    # the fuzzer's seeds: every file here but the hang (it is refused in the first bytes anyway)
    os.makedirs(SEEDS, exist_ok=True)
    for name in files:
        shutil.copy(os.path.join(HERE, name), os.path.join(SEEDS, name))
    print('%d files, %d bytes' % (len(files), sum(len(d) for d in files.values())))


main()
