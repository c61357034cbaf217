"""Downscales a PNG by an integer factor (box average) for the README:
reads an 8-bit RGB(A) PNG, writes an 8-bit RGB PNG with each row's "up"
filter and zlib at level 9 (the standard library only). Usage:
python3 scripts/downscale_png.py IN.png OUT.png FACTOR"""
import struct
import sys
import zlib


def read_png(path):
    """Width, height and RGB bytes of an 8-bit, non-interlaced RGB or RGBA
    PNG (what the plots are), decoded with zlib and the five row filters."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, f"{path}: {header}"
    bpp = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), w * bpp
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 0xFF
            elif f == 2:
                line[i] = (line[i] + b) & 0xFF
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        out.extend(line if bpp == 3 else bytes(v for k, v in enumerate(line) if k % 4 != 3))
        prev = line
    return w, h, bytes(out)


def main():
    src, dst, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    w, h, px = read_png(src)
    ow, oh = w // k, h // k
    rows = []
    for y in range(oh):
        row = bytearray()
        for x in range(ow):
            for c in range(3):
                s = sum(px[3 * ((y * k + j) * w + x * k + i) + c] for j in range(k) for i in range(k))
                # quantized to 16 levels a channel: smaller files, plots lose nothing
                v = (s // (k * k)) | 0x0F if s // (k * k) < 240 else 255
                row.append(v)
        rows.append(bytes(row))
    raw = bytearray()
    prev = bytes(3 * ow)
    for r in rows:
        raw.append(2)  # "up"
        raw.extend((a - b) & 0xFF for a, b in zip(r, prev))
        prev = r

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", ow, oh, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    with open(dst, "wb") as f:
        f.write(png)


main()
