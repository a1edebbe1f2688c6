"""8-bit PNG files in pure Python (zlib + struct): no image library needed."""
import struct
import zlib

import numpy as np


def write_png(path, image):
    """Writes a uint8 array (height, width, 3 or 4) or a Render (its rgba) as an 8-bit PNG."""
    a = np.asarray(getattr(image, "rgba", image))
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError("write_png: expected a uint8 array of shape (height, width, 3 or 4)")
    h, w, c = a.shape
    if h == 0 or w == 0:
        raise ValueError("write_png: the image is empty (%d x %d pixels); PNG needs at least 1 x 1" % (w, h))
    raw = b"".join(b"\x00" + a[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    head = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def read_png(path):
    """Reads an 8-bit, non-interlaced greyscale, RGB or RGBA PNG into a uint8 array (height, width, channels).

    A file that is not such a PNG, or is truncated or corrupt, raises ValueError naming the file and the fault."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG file" % path)

    def corrupt(what):
        return ValueError("%s: corrupt PNG file: %s" % (path, what))

    pos, idat, head = 8, [], None
    while pos < len(data):
        if pos + 12 > len(data):
            raise corrupt("truncated chunk header at byte %d" % pos)
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if pos + 12 + n > len(data):
            raise corrupt("chunk %r at byte %d is truncated (%d bytes announced)" % (kind.decode("latin-1"), pos, n))
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise corrupt("chunk %r at byte %d fails its CRC" % (kind.decode("latin-1"), pos))
        if kind == b"IHDR":
            if n != 13:
                raise corrupt("IHDR of %d bytes (13 expected)" % n)
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + n
    if head is None:
        raise corrupt("no IHDR chunk")
    if not idat:
        raise corrupt("no IDAT chunk")
    w, h, depth, ctype, _, _, interlace = head
    if w == 0 or h == 0:
        raise corrupt("empty image (%d x %d)" % (w, h))
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
    if depth != 8 or channels is None or interlace:
        raise ValueError("%s: only 8-bit non-interlaced grey/RGB/RGBA PNG is read" % path)
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as e:
        raise corrupt("the image data does not decompress (%s)" % e) from None
    stride = w * channels
    if len(raw) != h * (stride + 1):
        raise corrupt("the image data holds %d bytes, %d x %d pixels need %d" % (len(raw), w, h, h * (stride + 1)))
    out = np.zeros((h, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(h):
        ftype = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        if ftype == 0:
            cur = line
        elif ftype == 2:
            cur = (line + prev) & 255
        elif ftype in (1, 3, 4):  # sub, average, Paeth: left neighbours first
            cur = line.copy()
            for x in range(stride):
                left = cur[x - channels] if x >= channels else 0
                up = prev[x]
                if ftype == 1:
                    pred = left
                elif ftype == 3:
                    pred = (left + up) >> 1
                else:
                    ul = prev[x - channels] if x >= channels else 0
                    p = left + up - ul
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
                cur[x] = (cur[x] + pred) & 255
        else:
            raise ValueError("%s: bad PNG filter %d" % (path, ftype))
        out[y] = cur
        prev = cur
    return out.astype(np.uint8).reshape(h, w, channels)
