"""Downscales a PNG by an integer factor (box average) for the README:
reads it through `convert FILE.png ppm:-`, writes an 8-bit RGB PNG with
each row's "up" filter and zlib at level 9. Usage:
python3 scripts/downscale_png.py IN.png OUT.png FACTOR"""
import struct
import subprocess
import sys
import zlib


def read_ppm(path):
    data = subprocess.run(["convert", path, "ppm:-"], check=True, capture_output=True).stdout
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end : end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b"P6" and fields[3] == b"255", fields
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1 : pos + 1 + 3 * w * h]


def main():
    src, dst, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    w, h, px = read_ppm(src)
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
