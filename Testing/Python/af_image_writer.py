"""Write greyscale PNG and TIFF files byte by byte (zlib and struct only), independently of VTK's
image readers and writers, so that a test of the Angiogram Reader does not share their row-order
conventions. Row 0 of the array is the first row stored in the file."""
import struct
import zlib

import numpy as np


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def write_png(path, pixels):
    """pixels: 2-D uint8 or uint16 array (rows, columns), or 3-D (rows, columns, 3) for RGB."""
    pixels = np.asarray(pixels)
    if pixels.dtype not in (np.uint8, np.uint16):
        raise ValueError("PNG holds 8- or 16-bit unsigned samples")
    rows, columns = pixels.shape[:2]
    colour_type = 2 if pixels.ndim == 3 else 0
    depth = 8 * pixels.dtype.itemsize
    raw = pixels.astype(">u%d" % pixels.dtype.itemsize).reshape(rows, -1)
    body = b"".join(b"\0" + raw[r].tobytes() for r in range(rows))  # filter type 0 on each row
    header = struct.pack(">IIBBBBB", columns, rows, depth, colour_type, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", header) + png_chunk(b"IDAT", zlib.compress(body))
                + png_chunk(b"IEND", b""))


def write_angiogram_png(path, pixels, pixel_spacing_mm=(0.3, 0.3)):
    """A greyscale angiogram as the Angiogram Reader takes it: the PNG and its JSON sidecar."""
    import json
    write_png(path, pixels)
    with open(path + ".json", "w") as f:
        json.dump({"pixel_spacing_mm": list(pixel_spacing_mm)}, f)


def write_tiff(path, pages, orientation=None):
    """pages: one 2-D array (rows, columns) or a list of them, all uint8, uint16 or float32; each is one
    page (image file directory), uncompressed, little endian. orientation: the Orientation tag (274)
    to write, or None to leave it out (TIFF's default, 1 = row 0 at the top)."""
    if isinstance(pages, np.ndarray) and pages.ndim == 2:
        pages = [pages]
    pages = [np.ascontiguousarray(p) for p in pages]
    out = bytearray(b"II*\0" + struct.pack("<I", 0))
    previous_link = 4  # where the offset of the next IFD goes
    for page in pages:
        rows, columns = page.shape
        data = page.astype(page.dtype.newbyteorder("<")).tobytes()
        data_offset = len(out)
        out += data
        if len(out) % 2:
            out += b"\0"
        sample_format = 3 if page.dtype.kind == "f" else 1
        entries = [
            (256, 4, 1, columns), (257, 4, 1, rows), (258, 3, 1, 8 * page.dtype.itemsize), (259, 3, 1, 1),
            (262, 3, 1, 1), (273, 4, 1, data_offset), (277, 3, 1, 1), (278, 4, 1, rows),
            (279, 4, 1, len(data)), (284, 3, 1, 1), (339, 3, 1, sample_format)]
        if orientation is not None:
            entries.append((274, 3, 1, orientation))
        entries.sort()
        ifd_offset = len(out)
        struct.pack_into("<I", out, previous_link, ifd_offset)
        out += struct.pack("<H", len(entries))
        for tag, kind, count, value in entries:
            packed = struct.pack("<H", value) + b"\0\0" if kind == 3 else struct.pack("<I", value)
            out += struct.pack("<HHI", tag, kind, count) + packed
        previous_link = len(out)
        out += struct.pack("<I", 0)
    with open(path, "wb") as f:
        f.write(bytes(out))
