"""The Angiogram Reader puts pixel (u, v) = (column, row of the stored image) at point (u, v, 0) for
DICOM (XA multi-frame, RLE, RF, DX), PNG and TIFF written here independently of VTK; it reports the
acquisition metadata of the header and of a JSON sidecar; the phantom's angiograms round-trip
through 16-bit PNG with their projection matrix; and bad input gives a message, never a crash."""
import json
import os
import shutil
import struct
import tempfile
import zlib

import numpy as np
import pydicom
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_dicom_writer import write_projection
from af_image_writer import png_chunk, write_png, write_tiff
from af_test_support import Checks, load_plugin, made_with_messages, parse_args

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_angiogram_")
PYDICOM = os.path.join(os.path.dirname(pydicom.__file__), "data", "test_files")
BRIGHT = (37, 11)  # (u, v): column 37, row 11 of the stored image


def read(path, **properties):
    return made_with_messages(AngiogramReader, FileName=path, **properties)


def pixels(image):
    """The image as an array [v, u]."""
    w, h, d = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetArray("Intensity")).reshape(h, w)


def field(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    if array is None:
        return None
    if array.IsA("vtkStringArray"):
        return array.GetValue(0)
    return [array.GetComponent(0, i) for i in range(array.GetNumberOfComponents())]


def check_geometry(image, name, shape):
    rows, columns = shape
    checks.expect(image.GetDimensions() == (columns, rows, 1), "%s: dimensions %s" % (name, image.GetDimensions()))
    checks.expect(image.GetOrigin() == (0.0, 0.0, 0.0) and image.GetSpacing() == (1.0, 1.0, 1.0),
                  "%s: origin 0, spacing 1 (pixel units)" % name)
    values = vtk_to_numpy(image.GetPointData().GetArray("Intensity"))
    brightest = image.GetPoint(int(np.argmax(values)))
    checks.expect(brightest == (BRIGHT[0], BRIGHT[1], 0.0),
                  "%s: the bright pixel (u, v) = %s is at point %s" % (name, BRIGHT, brightest))


def pattern(rows, columns, dtype, seed, peak):
    image = np.random.default_rng(seed).integers(0, peak // 2, size=(rows, columns)).astype(dtype)
    image[BRIGHT[1], BRIGHT[0]] = peak
    return image


# Multi-frame XA, 16-bit, with every geometry tag; row spacing 0.2 mm differs from column spacing 0.3.
xa_frames = np.stack([pattern(24, 50, np.uint16, k, 4000 + 100 * k) for k in range(3)])
xa = write_projection(os.path.join(work, "run.dcm"), xa_frames, "XA", imager_pixel_spacing=(0.2, 0.3),
                      pixel_spacing=(0.15, 0.15), source_to_detector=1100.0, source_to_patient=785.5,
                      primary_angle=-30.5, secondary_angle=12.0)
for compress in (False, True):
    path = xa if not compress else write_projection(
        os.path.join(work, "run_rle.dcm"), xa_frames, "XA", imager_pixel_spacing=(0.2, 0.3),
        source_to_detector=1100.0, source_to_patient=785.5, primary_angle=-30.5, secondary_angle=12.0, compress=True)
    name = "XA" + (" RLE" if compress else "")
    reader, image, messages = read(path)
    checks.expect(reader.GetPropertyValue("FrameCount") == 3, "%s: FrameCount 3" % name)
    checks.expect(list(reader.GetPropertyValue("FrameRange")) == [0, 2], "%s: FrameRange 0-2" % name)
    for frame in range(3):
        reader.Frame = frame
        reader.UpdatePipeline()
        image = servermanager.Fetch(reader)
        check_geometry(image, "%s frame %d" % (name, frame), xa_frames.shape[1:])
        checks.expect(np.array_equal(pixels(image), xa_frames[frame]), "%s frame %d: values as stored" % (name, frame))
        checks.expect(image.GetPointData().GetArray("Intensity").GetDataTypeAsString() == "unsigned short",
                      "%s: unsigned short scalars" % name)
        checks.expect(field(image, "Frame") == [frame] and field(image, "FrameCount") == [3], "%s: Frame fields" % name)
    checks.expect(field(image, "PixelSpacing") == [0.3, 0.2], "%s: PixelSpacing (du, dv) = (0.3, 0.2), got %s"
                  % (name, field(image, "PixelSpacing")))
    checks.expect(field(image, "PixelSpacingSource") == "ImagerPixelSpacing", "%s: spacing from (0018,1164)" % name)
    checks.expect(field(image, "ImagerPixelSpacing") == [0.3, 0.2], "%s: ImagerPixelSpacing" % name)
    checks.expect(field(image, "SourceToDetectorDistance") == [1100.0], "%s: SID" % name)
    checks.expect(field(image, "SourceToPatientDistance") == [785.5], "%s: SOD" % name)
    checks.expect(field(image, "PrimaryAngle") == [-30.5] and field(image, "SecondaryAngle") == [12.0],
                  "%s: positioner angles" % name)
    checks.expect(field(image, "Modality") == "XA" and field(image, "MetadataSource") == "DICOM",
                  "%s: modality and metadata source" % name)
    checks.expect(field(image, "ProjectionMatrix") is None, "%s: no projection matrix without a sidecar" % name)
    Delete(reader)

# 8-bit single-frame RF; DX with only Pixel Spacing (0028,0030) and a view position.
rf_pixels = pattern(30, 40, np.uint8, 7, 250)
reader, image, messages = read(write_projection(os.path.join(work, "rf.dcm"), rf_pixels, "RF", compress=True))
check_geometry(image, "RF 8-bit RLE", rf_pixels.shape)
checks.expect(np.array_equal(pixels(image), rf_pixels), "RF: values as stored")
checks.expect(field(image, "PixelSpacing") is None and field(image, "SourceToDetectorDistance") is None,
              "RF without geometry tags: no spacing or distance arrays")
checks.expect(field(image, "Modality") == "RF", "RF: modality")
Delete(reader)
dx_pixels = pattern(20, 64, np.uint16, 8, 60000)
reader, image, messages = read(write_projection(os.path.join(work, "chest.dcm"), dx_pixels, "DX",
                                                pixel_spacing=(0.14, 0.15), view_position="PA"))
check_geometry(image, "DX", dx_pixels.shape)
checks.expect(np.array_equal(pixels(image), dx_pixels), "DX: values as stored")
checks.expect(reader.GetPropertyValue("FrameCount") == 1, "DX: one frame")
checks.expect(field(image, "PixelSpacing") == [0.15, 0.14] and field(image, "PixelSpacingSource") == "PixelSpacing",
              "DX: spacing falls back to (0028,0030)")
checks.expect(field(image, "ImagerPixelSpacing") is None, "DX: a calibrated spacing is not called ImagerPixelSpacing")
checks.expect(field(image, "ViewName") == "PA", "DX: ViewPosition is the view name")
checks.expect(field(image, "PrimaryAngle") is None, "DX: no angle recorded, none reported")
Delete(reader)

# Compressed transfer syntaxes GDCM decodes: pydicom's lossless codings of MR_small, relabelled as
# XA (pixel data untouched), against pydicom's own decoding of the uncompressed file.
reference = pydicom.dcmread(os.path.join(PYDICOM, "MR_small.dcm")).pixel_array.astype(np.float64)
for name in ("MR_small_RLE.dcm", "MR_small_jpeg_ls_lossless.dcm", "MR_small_jp2klossless.dcm",
             "MR_small_bigendian.dcm", "MR_small_implicit.dcm"):
    ds = pydicom.dcmread(os.path.join(PYDICOM, name))
    ds.SOPClassUID = ds.file_meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.12.1"
    ds.Modality = "XA"
    path = os.path.join(work, "xa_" + name)
    ds.save_as(path)
    reader, image, messages = read(path)
    syntax = ds.file_meta.TransferSyntaxUID.name
    checks.expect(image.GetDimensions() == (64, 64, 1), "%s: decoded (%s)" % (syntax, messages[:200]))
    if image.GetNumberOfPoints():
        checks.expect(np.array_equal(pixels(image), reference), "%s: values equal pydicom's" % syntax)
        checks.expect(image.GetPointData().GetArray("Intensity").GetDataTypeAsString() == "float",
                      "%s: signed pixels are float" % syntax)
    Delete(reader)

# MONOCHROME1: GDCM inverts to MONOCHROME2, and the reader says so.
ramp = (np.arange(12 * 10, dtype=np.uint16).reshape(12, 10) * 30)
reader, image, messages = read(write_projection(os.path.join(work, "mono1.dcm"), ramp, "XA",
                                                extra={"PhotometricInterpretation": "MONOCHROME1"}))
checks.expect("MONOCHROME1" in messages and field(image, "PhotometricInterpretation") == "MONOCHROME1",
              "MONOCHROME1 is reported")
checks.expect(np.array_equal(pixels(image), 65535 - ramp), "MONOCHROME1 reads inverted, high = bright")
Delete(reader)

# 16-bit PNG with a sidecar beside it (angio.png.json); 8-bit PNG without one.
png_pixels = pattern(24, 50, np.uint16, 9, 65535)
png = os.path.join(work, "angio.png")
write_png(png, png_pixels)
sidecar = {"format": "angiofusion-angiogram-sidecar", "version": 1, "pixel_spacing_mm": [0.3, 0.2],
           "source_to_detector_mm": 1000, "source_to_patient_mm": 750, "primary_angle_deg": 90,
           "secondary_angle_deg": -5, "view_name": "LAT", "modality": "XA", "image_size_px": [50, 24]}
with open(png + ".json", "w") as f:
    json.dump(sidecar, f)
reader, image, messages = read(png)
check_geometry(image, "PNG 16-bit", png_pixels.shape)
checks.expect(np.array_equal(pixels(image), png_pixels), "PNG 16-bit: values as stored, row 0 first")
checks.expect(image.GetPointData().GetArray("Intensity").GetDataTypeAsString() == "unsigned short", "PNG: unsigned short")
checks.expect(field(image, "PixelSpacing") == [0.3, 0.2] and field(image, "PixelSpacingSource") == "sidecar",
              "PNG: spacing from the sidecar")
checks.expect(field(image, "SourceToDetectorDistance") == [1000] and field(image, "SourceToPatientDistance") == [750],
              "PNG: distances from the sidecar")
checks.expect(field(image, "PrimaryAngle") == [90] and field(image, "SecondaryAngle") == [-5], "PNG: angles")
checks.expect(field(image, "ViewName") == "LAT" and field(image, "Modality") == "XA", "PNG: view name and modality")
checks.expect(field(image, "MetadataSource") == "sidecar", "PNG: metadata source is the sidecar")
checks.expect(not messages.strip(), "PNG with a valid sidecar: no messages (%r)" % messages[:200])
Delete(reader)
png8_pixels = pattern(24, 50, np.uint8, 10, 255)
png8 = os.path.join(work, "plain8.png")
write_png(png8, png8_pixels)
reader, image, messages = read(png8)
check_geometry(image, "PNG 8-bit", png8_pixels.shape)
checks.expect(np.array_equal(pixels(image), png8_pixels), "PNG 8-bit: values as stored")
checks.expect(field(image, "MetadataSource") == "none" and field(image, "PixelSpacing") is None
              and field(image, "Modality") == "unknown", "PNG without a sidecar: nothing known")
Delete(reader)
grey_rgb = os.path.join(work, "grey_rgb.png")
write_png(grey_rgb, np.repeat(png8_pixels[:, :, np.newaxis], 3, axis=2))
reader, image, messages = read(grey_rgb)
checks.expect(np.array_equal(pixels(image), png8_pixels), "an RGB PNG with R = G = B reads as its grey")
Delete(reader)

# TIFF: 16-bit with the sidecar named after its stem (angio16.json); an Orientation tag does not flip
# rows; a multi-page float TIFF holds frames.
tiff_pixels = pattern(24, 50, np.uint16, 11, 50000)
for orientation in (None, 1, 4):
    tiff = os.path.join(work, "angio16_%s.tif" % orientation)
    write_tiff(tiff, tiff_pixels, orientation=orientation)
    with open(os.path.splitext(tiff)[0] + ".json", "w") as f:
        json.dump({"pixel_spacing_mm": 0.25, "source_to_detector_mm": 1200}, f)
    reader, image, messages = read(tiff)
    check_geometry(image, "TIFF 16-bit orientation %s" % orientation, tiff_pixels.shape)
    checks.expect(np.array_equal(pixels(image), tiff_pixels), "TIFF orientation %s: values in stored row order" % orientation)
    checks.expect(field(image, "PixelSpacing") == [0.25, 0.25] and field(image, "SourceToDetectorDistance") == [1200],
                  "TIFF: metadata from <stem>.json")
    Delete(reader)
pages = [pattern(24, 50, np.uint16, 20 + k, 1000).astype(np.float32) / 7.0 for k in range(3)]
multipage = os.path.join(work, "pages.tif")
write_tiff(multipage, pages)
reader, image, messages = read(multipage, Frame=2)
check_geometry(image, "TIFF float page 2", pages[2].shape)
checks.expect(reader.GetPropertyValue("FrameCount") == 3, "multi-page TIFF: three frames")
checks.expect(image.GetPointData().GetArray("Intensity").GetDataTypeAsString() == "float", "float TIFF: float scalars")
checks.expect(np.array_equal(pixels(image), pages[2]), "multi-page TIFF: page 2's values")
Delete(reader)

# The phantom's four angiograms: 16-bit PNG plus a sidecar with the phantom's projection matrix,
# read back identical; the pellets sit where that matrix projects them.
phantom = StereotacticPhantom()
for port in range(1, 5):
    original = servermanager.Fetch(phantom, idx=port)
    w, h, _ = original.GetDimensions()
    view = field(original, "ViewName")
    P = field(original, "ProjectionMatrix")
    meta = {"pixel_spacing_mm": field(original, "ImagerPixelSpacing"),
            "source_to_detector_mm": field(original, "SourceToDetectorDistance")[0],
            "source_to_patient_mm": field(original, "SourceToPatientDistance")[0],
            "view_name": view, "modality": "XA", "image_size_px": [w, h], "projection_matrix": P}
    for channel in ("Unsubtracted", "Markers"):
        values = vtk_to_numpy(original.GetPointData().GetArray(channel)).reshape(h, w).astype(np.float64)
        stored = np.round(values / values.max() * 65535).astype(np.uint16)
        path = os.path.join(work, "%s_%s.png" % (view, channel))
        write_png(path, stored)
        with open(path + ".json", "w") as f:
            json.dump(meta, f)
        reader, image, messages = read(path)
        name = "phantom %s %s" % (view, channel)
        checks.expect(np.array_equal(pixels(image), stored), "%s: pixels read back identical" % name)
        checks.expect(field(image, "ProjectionMatrix") == P, "%s: projection matrix read back identical" % name)
        checks.expect(field(image, "ViewName") == view and field(image, "PixelSpacing") == meta["pixel_spacing_mm"],
                      "%s: view name and spacing" % name)
        if channel == "Markers":
            projections = original.GetFieldData().GetArray("PelletProjections")
            visible = original.GetFieldData().GetArray("PelletVisible")
            markers = pixels(image).astype(np.float64)
            Pm = np.array(field(image, "ProjectionMatrix")).reshape(3, 4)
            positions = original.GetFieldData().GetArray("PelletPositions")
            worst = 0.0
            for i in range(projections.GetNumberOfTuples()):
                if not visible.GetValue(i):
                    continue
                x = Pm @ np.append(positions.GetTuple3(i), 1.0)
                u, v = x[0] / x[2], x[1] / x[2]
                u0, v0 = int(round(u)), int(round(v))
                window = markers[v0 - 4:v0 + 5, u0 - 4:u0 + 5]
                vv, uu = np.mgrid[v0 - 4:v0 + 5, u0 - 4:u0 + 5]
                centroid = ((window * uu).sum() / window.sum(), (window * vv).sum() / window.sum())
                worst = max(worst, abs(centroid[0] - u), abs(centroid[1] - v))
            checks.expect(worst < 0.1, "%s: pellet centroids within 0.1 px of P's projection (%.3f)" % (name, worst))
        Delete(reader)
Delete(phantom)

# Every pydicom test file: each loads or says why; none crashes the process.
loaded = refused = 0
for name in sorted(os.listdir(PYDICOM)):
    if not name.endswith(".dcm"):
        continue
    reader, image, messages = read(os.path.join(PYDICOM, name))
    if image.GetNumberOfPoints() > 0:
        loaded += 1
    else:
        refused += 1
        checks.expect("Angiogram Reader:" in messages, "%s: refused with a message (%r)" % (name, messages[:150]))
    Delete(reader)
checks.expect(refused >= 30, "pydicom's files (CT, MR, RT, SR, colour, broken): %d load, %d refused with a message"
              % (loaded, refused))

# Bad input: a message naming what to fix, and an empty output.
bad = os.path.join(work, "bad")
os.makedirs(bad)


def bad_file(name, content):
    path = os.path.join(bad, name)
    with open(path, "wb" if isinstance(content, bytes) else "w") as f:
        f.write(content)
    return path


with open(xa, "rb") as f:
    xa_bytes = f.read()
with open(png, "rb") as f:
    png_bytes = f.read()
colour = np.zeros((8, 8, 3), np.uint8)
colour[2, 3] = (200, 10, 10)
write_png(os.path.join(bad, "colour.png"), colour)
write_png(os.path.join(bad, "malformed.png"), png_pixels)
bad_file("malformed.png.json", '{\n  "pixel_spacing_mm": [0.3, 0.3],\n  "source_to_detector_mm": \n}\n')
write_png(os.path.join(bad, "negative.png"), png_pixels)
bad_file("negative.png.json", json.dumps({"pixel_spacing_mm": [-0.3, 0.3]}))
write_png(os.path.join(bad, "wrongsize.png"), png_pixels)
bad_file("wrongsize.png.json", json.dumps({"image_size_px": [512, 512]}))
write_png(os.path.join(bad, "badmatrix.png"), png_pixels)
bad_file("badmatrix.png.json", json.dumps({"projection_matrix": [1, 2, 3]}))
corrupt = bytearray(png_bytes)
corrupt[png_bytes.index(b"IDAT") + 10] ^= 0xFF
bad_file("corrupt.png", bytes(corrupt))
short_rows = b"".join(b"\0" + png_pixels[r].astype(">u2").tobytes() for r in range(12))
bad_file("short.png", b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 50, 24, 16, 0, 0, 0, 0))
         + png_chunk(b"IDAT", zlib.compress(short_rows)) + png_chunk(b"IEND", b""))
write_tiff(os.path.join(bad, "huge.tif"), tiff_pixels)
with open(os.path.join(bad, "huge.tif"), "rb") as f:
    huge = bytearray(f.read())
for tag in (256, 257):  # ImageWidth, ImageLength
    at = huge.index(struct.pack("<HHI", tag, 4, 1))
    huge[at + 8:at + 12] = struct.pack("<I", 100000)
bad_file("huge.tif", bytes(huge))
zero_spacing = write_projection(os.path.join(bad, "zero_spacing.dcm"), xa_frames[0], "XA",
                                extra={"ImagerPixelSpacing": [0.0, 0.3]})
negative_sid = write_projection(os.path.join(bad, "negative_sid.dcm"), xa_frames[0], "XA",
                                extra={"DistanceSourceToDetector": -1000.0})
cases = [
    (os.path.join(bad, "no_such.dcm"), {}, "does not exist"),
    (bad, {}, "is a folder"),
    (bad_file("notes.dcm", "just text\n" * 20), {}, "neither DICOM"),
    (bad_file("truncated.dcm", xa_bytes[:len(xa_bytes) - 1000]), {}, "truncated"),
    (bad_file("truncated.png", png_bytes[:len(png_bytes) // 2]), {}, "is truncated"),
    (os.path.join(bad, "corrupt.png"), {}, "fails its CRC check"),
    (os.path.join(bad, "short.png"), {}, "image data ends after"),
    (os.path.join(bad, "huge.tif"), {}, "more than this reader decodes"),
    (bad_file("broken.tif", b"II*\0" + b"\xff" * 40), {}, "cannot read"),
    (os.path.join(PYDICOM, "rtplan.dcm"), {}, "no pixel data"),
    (os.path.join(PYDICOM, "SC_rgb_small_odd.dcm"), {}, "colour"),
    (os.path.join(PYDICOM, "no_meta.dcm"), {}, "Part 10"),
    (os.path.join(bad, "colour.png"), {}, "colour image"),
    (xa, {"Frame": 3}, "Frame 3 is out of range"),
    (xa, {"Frame": -1}, "out of range"),
    (os.path.join(bad, "malformed.png"), {}, "not valid JSON at line 4"),
    (os.path.join(bad, "negative.png"), {}, "must be positive"),
    (os.path.join(bad, "wrongsize.png"), {}, "describes a 512 x 512 image"),
    (os.path.join(bad, "badmatrix.png"), {}, "projection_matrix"),
    (png, {"SidecarFileName": os.path.join(bad, "missing.json")}, "fix SidecarFileName"),
    (zero_spacing, {}, "ImagerPixelSpacing (0018,1164)"),
    (negative_sid, {}, "DistanceSourceToDetector (0018,1110)"),
]
for path, properties, expected in cases:
    reader, image, messages = read(path, **properties)
    label = "%s %s" % (os.path.basename(path), properties or "")
    checks.expect(expected in messages, "%s: the error says %r; got %r" % (label, expected, messages[:300]))
    checks.expect(image.GetNumberOfPoints() == 0, "%s: no output" % label)
    Delete(reader)

# A sidecar can replace an invalid header value (with a warning).
with open(zero_spacing + ".json", "w") as f:
    json.dump({"pixel_spacing_mm": [0.3, 0.2]}, f)
reader, image, messages = read(zero_spacing)
checks.expect(image.GetNumberOfPoints() > 0 and field(image, "PixelSpacing") == [0.3, 0.2]
              and field(image, "MetadataSource") == "DICOM+sidecar", "the sidecar's spacing replaces an invalid header's")
checks.expect("is used instead" in messages, "and says so (%r)" % messages[:200])
Delete(reader)

# File > Open asks the reader: it claims projection radiographs, and greyscale PNG and TIFF with a
# sidecar (an angiogram's), not a CT slice nor an image without a sidecar (ParaView's readers read
# those; test_readers_by_file_type.py has the colour cases).
factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()


def offered(path):
    readers = factory.GetPossibleReaders(path, servermanager.ActiveConnection.Session)
    return "AFAngiogramReader" in [readers.GetString(i) for i in range(readers.GetLength())]


checks.expect(offered(xa) and offered(png) and offered(tiff),
              "File > Open offers the reader for XA, and for a greyscale PNG and TIFF with a sidecar")
checks.expect(not offered(multipage), "File > Open leaves a TIFF without a sidecar to ParaView's readers")
checks.expect(not offered(os.path.join(PYDICOM, "CT_small.dcm")), "File > Open does not offer it for a CT slice")

# The proxies: File > Open's reader and its twin in Sources > Stereotaxy (ParaView 5.11's menus leave
# out readers); every visible property is documented.
for reader_name, name, extensions in (("AFAngiogramReader", "AngiogramReader", {"dcm", "png", "tif", "tiff"}),
                                      ("FiducialReader", "FiducialReaderFromMenu", {"csv", "fcsv", "mrk.json"})):
    reader_prototype = servermanager.ProxyManager().GetPrototypeProxy("sources", reader_name)
    prototype = servermanager.ProxyManager().GetPrototypeProxy("sources", name)
    checks.expect(reader_prototype is not None and prototype is not None,
                  "the sources group holds %s and %s" % (reader_name, name))
    factory = reader_prototype.GetHints().FindNestedElementByName("ReaderFactory")
    checks.expect(factory is not None and extensions <= set(factory.GetAttribute("extensions").split()),
                  "%s: File > Open offers it for %s" % (name, sorted(extensions)))
    hints = prototype.GetHints()
    menu = hints.FindNestedElementByName("ShowInMenu")
    checks.expect(menu is not None and menu.GetAttribute("category") == "Stereotaxy"
                  and hints.FindNestedElementByName("ReaderFactory") is None, "%s: in Sources > Stereotaxy" % name)
    iterator = prototype.NewPropertyIterator()
    iterator.Begin()
    while not iterator.IsAtEnd():
        prop = iterator.GetProperty()
        doc = prop.GetDocumentation()
        checks.expect(doc is not None and doc.GetDescription().strip(), "%s.%s is documented" % (name, iterator.GetKey()))
        iterator.Next()

shutil.rmtree(work, ignore_errors=True)
checks.finish()
