#!/usr/bin/env python3
"""Writes the fuzz harnesses' seed corpora: small valid files of every format the parsers read,
assembled byte by byte here (standard library only), plus the frame models the plugin ships.

Usage: make_seeds.py OUTPUT_FOLDER; writes OUTPUT_FOLDER/<harness>/<seed>, one folder per
harness of Testing/Fuzz (nifti_header, nifti_file, dicom_scan, slice_geometry,
angiogram_metadata, png_check, tiff_check, fiducial_file, frame_model). Idempotent: the same files each run.
"""
import gzip
import json
import pathlib
import random
import struct
import sys
import zlib

out = pathlib.Path(sys.argv[1])
source = pathlib.Path(__file__).resolve().parents[2]


def write(harness, name, data):
    folder = out / harness
    folder.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    (folder / name).write_bytes(data)


# NIfTI-1 and NIfTI-2 ------------------------------------------------------------------------
def nifti1(dims=(4, 3, 2), datatype=4, bitpix=16, endian="<", sform=False, qform=False,
           voxels=True, magic=b"n+1"):
    h = bytearray(352)
    struct.pack_into(endian + "i", h, 0, 348)
    rank = len(dims)
    struct.pack_into(endian + "8h", h, 40, rank, *dims, *([1] * (7 - rank)))
    struct.pack_into(endian + "hh", h, 70, datatype, bitpix)
    struct.pack_into(endian + "8f", h, 76, -1.0 if qform else 1.0, 0.9, 0.8, 1.5, 2.0, 1, 1, 1)
    struct.pack_into(endian + "fff", h, 108, 352.0, 1.0 if datatype != 16 else 0.0, 0.0)
    h[123] = 10  # mm and seconds
    h[148:148 + 5] = b"seed\0"
    if qform:
        struct.pack_into(endian + "h", h, 252, 1)
        struct.pack_into(endian + "6f", h, 256, 0.1, 0.2, 0.3, -10.0, 20.0, 30.0)
    if sform:
        struct.pack_into(endian + "h", h, 254, 2)
        struct.pack_into(endian + "12f", h, 280, 0, 0, 2.5, -10, -1.5, 0, 0, 20, 0, 1.25, 0, 30)
    h[344:348] = magic + b"\0"
    count = 1
    for d in dims[:3]:
        count *= d
    if len(dims) > 3:
        count *= dims[3]
    data = bytes(h)
    if voxels:
        data += bytes((n * 7) % 251 for n in range(count * bitpix // 8))
    return data


def nifti2(dims=(3, 2, 2), endian="<"):
    h = bytearray(544)
    struct.pack_into(endian + "i", h, 0, 540)
    h[4:12] = b"n+2\0\r\n\x1a\n"
    struct.pack_into(endian + "hh", h, 12, 16, 32)  # float32
    rank = len(dims)
    struct.pack_into(endian + "8q", h, 16, rank, *dims, *([1] * (7 - rank)))
    struct.pack_into(endian + "8d", h, 104, 1.0, 1.0, 1.0, 2.0, 1, 1, 1, 1)
    struct.pack_into(endian + "q", h, 168, 544)
    struct.pack_into(endian + "dd", h, 176, 2.0, -1.0)
    struct.pack_into(endian + "ii", h, 344, 1, 0)
    struct.pack_into(endian + "6d", h, 352, 0.0, 0.7071, 0.0, 1.0, 2.0, 3.0)
    struct.pack_into(endian + "i", h, 500, 2)
    count = dims[0] * dims[1] * dims[2]
    return bytes(h) + b"".join(struct.pack(endian + "f", n * 0.5) for n in range(count))


niftis = {
    "le_int16_pixdim.nii": nifti1(),
    "be_int16_sform.nii": nifti1(endian=">", sform=True),
    "le_uint8_qform.nii": nifti1(datatype=2, bitpix=8, qform=True),
    "le_float_4d.nii": nifti1(dims=(3, 2, 2, 3), datatype=16, bitpix=32, sform=True),
    "le_double_2d.nii": nifti1(dims=(5, 4), datatype=64, bitpix=64),
    "le_int64_1d.nii": nifti1(dims=(6,), datatype=1024, bitpix=64),
    "pair_header.hdr": nifti1(magic=b"ni1", voxels=False),
    "v2_le_float_qform.nii": nifti2(),
    "v2_be_float.nii": nifti2(endian=">"),
}
for name, data in niftis.items():
    write("nifti_header", name, data[:544])
    write("nifti_file", name, data)
    write("nifti_file", name + ".gz", gzip.compress(data, mtime=0))


# DICOM Part 10 ------------------------------------------------------------------------------
class Dicom:
    def __init__(self, syntax="1.2.840.10008.1.2.1"):
        self.explicit = syntax != "1.2.840.10008.1.2"
        self.big = syntax == "1.2.840.10008.1.2.2"
        self.meta = bytearray()
        self.body = bytearray()
        self.element(0x0002, 0x0010, "UI", syntax.encode(), meta=True)

    def element(self, group, element, vr, value, meta=False, length=None):
        explicit = self.explicit or meta
        e = "<" if meta or not self.big else ">"
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
        n = len(value) if length is None else length
        head = struct.pack(e + "HH", group, element)
        if explicit:
            head += vr.encode()
            if vr in ("OB", "OW", "SQ", "UN", "UT", "OF"):
                head += b"\0\0" + struct.pack(e + "I", n)
            else:
                head += struct.pack(e + "H", n)
        else:
            head += struct.pack(e + "I", n)
        (self.meta if meta else self.body).extend(head + value)

    def text(self, group, element, vr, value):
        self.element(group, element, vr, value.encode())

    def ushort(self, group, element, value):
        self.element(group, element, "US", struct.pack(">H" if self.big else "<H", value))

    def sequence(self, group, element, items):
        e = ">" if self.big else "<"
        self.element(group, element, "SQ", b"", length=0xFFFFFFFF)
        for item in items:
            self.body.extend(struct.pack(e + "HHI", 0xFFFE, 0xE000, len(item)) + item)
        self.body.extend(struct.pack(e + "HHI", 0xFFFE, 0xE0DD, 0))

    def image(self, rows=2, columns=3, position="-120.5\\-99\\12.25", modality="CT"):
        self.text(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2")
        self.text(0x0008, 0x0060, "CS", modality)
        self.text(0x0008, 0x103E, "LO", "seed series")
        self.text(0x0020, 0x000E, "UI", "1.2.3.4.5")
        self.text(0x0020, 0x0013, "IS", "7")
        self.text(0x0020, 0x0032, "DS", position)
        self.text(0x0020, 0x0037, "DS", "1\\0\\0\\0\\0.9063\\0.4226")
        self.text(0x0028, 0x0008, "IS", "1")
        self.ushort(0x0028, 0x0010, rows)
        self.ushort(0x0028, 0x0011, columns)
        self.ushort(0x0028, 0x0100, 16)
        return self

    def pixels(self, count):
        self.element(0x7FE0, 0x0010, "OW", bytes(range(count % 256)) * (count // 256) +
                     bytes(count % 256))
        return self

    def encapsulated(self, fragments):
        e = ">" if self.big else "<"
        self.element(0x7FE0, 0x0010, "OB", b"", length=0xFFFFFFFF)
        self.body.extend(struct.pack(e + "HHI", 0xFFFE, 0xE000, 0))
        for f in fragments:
            self.body.extend(struct.pack(e + "HHI", 0xFFFE, 0xE000, len(f)) + f)
        self.body.extend(struct.pack(e + "HHI", 0xFFFE, 0xE0DD, 0))
        return self

    def bytes(self):
        group = struct.pack("<HH", 0x0002, 0x0000) + b"UL" + struct.pack("<HI", 4, len(self.meta))
        return b"\0" * 128 + b"DICM" + group + bytes(self.meta) + bytes(self.body)


def item(d_syntax, build):
    d = Dicom(d_syntax)
    build(d)
    return bytes(d.body)


explicit, implicit, big = "1.2.840.10008.1.2.1", "1.2.840.10008.1.2", "1.2.840.10008.1.2.2"
write("dicom_scan", "explicit_le.dcm", Dicom(explicit).image().pixels(12).bytes())
write("dicom_scan", "implicit_le.dcm", Dicom(implicit).image().pixels(12).bytes())
write("dicom_scan", "explicit_be.dcm", Dicom(big).image().pixels(12).bytes())
nested = Dicom(explicit)
inner = item(explicit, lambda d: d.text(0x0008, 0x1150, "UI", "1.2.3"))
nested.sequence(0x0008, 0x1140, [inner, inner])
nested.image().pixels(12)
write("dicom_scan", "nested_sequence.dcm", nested.bytes())
write("dicom_scan", "encapsulated.dcm",
      Dicom("1.2.840.10008.1.2.5").image(modality="XA").encapsulated([b"\x01\x02" * 8]).bytes())
write("dicom_scan", "no_pixels.dcm", Dicom(explicit).image().bytes())
pydicom_files = pathlib.Path("/usr/lib/python3/dist-packages/pydicom/data/test_files")
if pydicom_files.is_dir():  # Debian's python3-pydicom, when installed: real-world headers
    for path in sorted(pydicom_files.glob("*.dcm")):
        if path.stat().st_size <= 64 * 1024:
            write("dicom_scan", "pydicom_" + path.name, path.read_bytes())

# Slice stacks: FuzzedDataProvider bytes; a few fixed patterns and reproducible noise.
rng = random.Random(19)
for n, pattern in enumerate([b"\0" * 64, b"\x01" * 64, b"\xff" * 64, bytes(range(256))]):
    write("slice_geometry", "pattern%d" % n, pattern)
for n in range(12):
    write("slice_geometry", "noise%02d" % n, bytes(rng.randrange(256) for _ in range(200 + 40 * n)))

# Angiogram metadata: "\x01" + a sidecar, "\x00" + DICOM attribute strings as FuzzedDataProvider
# reads them (each ends with a backslash and one more byte; a doubled backslash is one backslash).
sidecar = {"format": "angiofusion-angiogram-sidecar", "version": 1,
           "pixel_spacing_mm": [0.3, 0.3], "source_to_detector_mm": 1100,
           "source_to_patient_mm": 800, "primary_angle_deg": -30, "secondary_angle_deg": 15,
           "view_name": "LAO30", "modality": "XA", "image_size_px": [1024, 1024],
           "projection_matrix": [1000, 0, 512, 100, 0, 1000, 512, 200, 0, 0, 1, 800],
           "description": "seed"}
write("angiogram_metadata", "sidecar_full.json", b"\x01" + json.dumps(sidecar).encode())
write("angiogram_metadata", "sidecar_spacing.json", b"\x01" + b'{"pixel_spacing_mm": [0.2, 0.25]}')
write("angiogram_metadata", "sidecar_empty.json", b"\x01{}")
tags = ["0.3\\0.3", "0.25\\0.25", "1100", "800", "-30.5", "15", "XA", "PA"]
write("angiogram_metadata", "dicom_tags",
      b"\x00" + b"".join(t.encode().replace(b"\\", b"\\\\") + b"\\\n" for t in tags) +
      json.dumps({"pixel_spacing_mm": [0.3, 0.3]}).encode())


# PNG ----------------------------------------------------------------------------------------
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(width, height, depth, colour, interlace=0, palette=None):
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[colour]
    bits = depth * channels

    def rows(w, h):
        line = (w * bits + 7) // 8
        return b"".join(bytes([y % 5]) + bytes((x * 31 + y) % 256 for x in range(line))
                        for y in range(h))

    if interlace:
        passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4),
                  (1, 0, 2, 2), (0, 1, 1, 2)]
        raw = b""
        for x0, y0, dx, dy in passes:
            w = (width - x0 + dx - 1) // dx if width > x0 else 0
            h = (height - y0 + dy - 1) // dy if height > y0 else 0
            if w and h:
                raw += rows(w, h)
    else:
        raw = rows(width, height)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth,
                                                            colour, 0, 0, interlace))
    if palette:
        data += chunk(b"PLTE", palette)
    data += chunk(b"tEXt", b"Comment\0seed")
    return data + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


write("png_check", "grey8.png", png(7, 5, 8, 0))
write("png_check", "grey16.png", png(4, 3, 16, 0))
write("png_check", "grey1.png", png(9, 2, 1, 0))
write("png_check", "rgb8.png", png(3, 3, 8, 2))
write("png_check", "rgba16.png", png(2, 2, 16, 6))
write("png_check", "indexed4.png", png(5, 4, 4, 3, palette=bytes(range(48))))
write("png_check", "grey_alpha8_interlaced.png", png(10, 9, 8, 4, interlace=1))
write("png_check", "grey8_interlaced.png", png(3, 2, 8, 0, interlace=1))

# TIFF ---------------------------------------------------------------------------------------
def tiff(pages, bits=16, endian="<", compression=1, tiled=False):
    """Classic TIFF, one strip (or one tile) per page of 4 x 3 pixels, the pixels first."""
    width, height = 4, 3
    size = width * height * bits // 8
    out = bytearray(b"II*\0" if endian == "<" else b"MM\0*") + struct.pack(endian + "I", 0)
    link = 4
    for p in range(pages):
        data_at = len(out)
        out += bytes((p * 17 + n) % 256 for n in range(size))
        layout = [(322, 3, 1, width), (323, 3, 1, height), (324, 4, 1, data_at), (325, 4, 1, size)] \
            if tiled else [(273, 4, 1, data_at), (278, 4, 1, height), (279, 4, 1, size)]
        entries = sorted([(256, 3, 1, width), (257, 3, 1, height), (258, 3, 1, bits),
                          (259, 3, 1, compression), (262, 3, 1, 1), (277, 3, 1, 1), (284, 3, 1, 1),
                          (339, 3, 1, 3 if bits == 32 else 1)] + layout)
        struct.pack_into(endian + "I", out, link, len(out))
        out += struct.pack(endian + "H", len(entries))
        for tag, kind, count, value in entries:
            packed = struct.pack(endian + "HH", value, 0) if kind == 3 else struct.pack(endian + "I", value)
            out += struct.pack(endian + "HHI", tag, kind, count) + packed
        link = len(out)
        out += struct.pack(endian + "I", 0)
    return bytes(out)


write("tiff_check", "grey16.tif", tiff(1))
write("tiff_check", "grey8_3pages.tif", tiff(3, bits=8))
write("tiff_check", "float32_be.tif", tiff(1, bits=32, endian=">"))
write("tiff_check", "lzw_tiled.tif", tiff(2, compression=5, tiled=True))

# Fiducial files: first byte 0 CSV, 1 .fcsv, 2 .mrk.json.
write("fiducial_file", "header.csv", "\0label,x,y,z\nA,1,2,3\nB,-4.5,5e1,6\n")
write("fiducial_file", "ras.csv", "\0# CoordinateSystem = RAS\nname,r,a,s\n\"a, b\",1,2,3\nc,4,5,6\n")
write("fiducial_file", "bare.csv", "\x001,2,3\n4,5,6\n")
write("fiducial_file", "slicer.fcsv",
      "\x01# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
      "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
      "vtkMRMLMarkupsFiducialNode_0,1,2,3,0,0,0,1,1,1,0,F-1,,\n"
      "vtkMRMLMarkupsFiducialNode_1,-1,2.5,3,0,0,0,1,1,1,0,F-2,desc,\n")
write("fiducial_file", "old.fcsv", "\x01# Markups fiducial file version = 4.6\n"
      "# CoordinateSystem = 0\nid_0,1,2,3,0,0,0,1,1,1,0,P1,,\n")
markups = {"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/"
                      "Markups/Resources/Schema/markups-schema-v1.0.3.json#",
           "markups": [{"type": "Fiducial", "coordinateSystem": "RAS", "coordinateUnits": "mm",
                        "controlPoints": [{"label": "A", "position": [1, 2, 3]},
                                          {"label": "B", "position": [-1.5, 2e2, 3]},
                                          {"position": [0, 0, 0]}]}]}
write("fiducial_file", "markups.mrk.json", b"\x02" + json.dumps(markups).encode())

# Frame models: the ones the plugin ships.
for model in sorted((source / "Filters" / "Common" / "FrameModels").glob("*.json")):
    write("frame_model", model.name, model.read_bytes())
