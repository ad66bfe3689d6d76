"""Hostile files and degenerate inputs, each made here from a valid file: the readers refuse them
with a message that names the field at fault (not a crash, not a wrong volume, not a misleading
reason), and the filters say when their input is empty."""
import gzip
import os
import shutil
import struct
import tempfile
import time

import nibabel
import numpy as np
import pydicom

from af_dicom_writer import write_projection, write_series
from af_image_writer import write_tiff
from af_test_support import Checks, captured_messages, load_plugin, made_with_messages, parse_args

from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_hostile_")


def volume_reader(path):
    return made_with_messages(MedicalVolumeReader, FileName=path)


def angiogram_reader(path):
    return made_with_messages(AngiogramReader, FileName=path)


def series(name, count=5):
    """A valid CT series of `count` 4 x 3 slices 2 mm apart in its own folder."""
    volume = np.arange(count * 12, dtype=float).reshape(count, 3, 4) * 10.0
    return write_series(os.path.join(work, name), volume, [1, 0, 0], [0, 1, 0],
                        [[-10.0, -20.0, 2.0 * k] for k in range(count)], (0.5, 0.5))


def pixel_data_length_at(data):
    """Byte offset of the 32-bit length of the top-level PixelData (explicit VR, OW/OB)."""
    at = data.rindex(b"\xe0\x7f\x10\x00")
    return at + 8


def patch(path, offset, value):
    with open(path, "r+b") as f:
        f.seek(offset)
        f.write(value)


# 1. A slice whose PixelData declares 0xFFFFFFF0 bytes: refused by AngioFusion's own scan, before
#    GDCM would allocate 4 GiB for it, and named as the reason the series lacks a slice.
files = series("huge_pixel_data")
with open(files[2], "rb") as f:
    at = pixel_data_length_at(f.read())
patch(files[2], at, struct.pack("<I", 0xFFFFFFF0))
start = time.time()
reader, image, messages = volume_reader(os.path.dirname(files[2]))
checks.expect(time.time() - start < 30, "the 0xFFFFFFF0 slice is refused at once (%.0f s)" % (time.time() - start))
checks.expect("PixelData (7FE0,0010) declares 4294967280 bytes" in messages,
              "the folder's error names the slice's PixelData length: %r" % messages[:600])
checks.expect("left out as damaged" in messages, "the gap is explained by the slice left out: %r" % messages[:600])
checks.expect(image.GetNumberOfPoints() == 0, "no volume from a series with a hostile slice")
Delete(reader)
reader, image, messages = volume_reader(files[2])
checks.expect("beyond the end of the file" in messages, "the slice itself is refused: %r" % messages[:400])
Delete(reader)

# 2. One slice of a series at x = 1e308, and one shifted 5 mm in its plane: refused, not stacked
#    in line with the others.
for x, expected in ((1e308, "more than 1e+07 mm from the origin"), (-5.0, "within the image plane")):
    files = series("position_%g" % x)
    ds = pydicom.dcmread(files[3])
    ds.ImagePositionPatient = [x, -20.0, 6.0]
    ds.save_as(files[3])
    reader, image, messages = volume_reader(os.path.dirname(files[3]))
    checks.expect(expected in messages and os.path.basename(files[3]) in messages,
                  "x = %g: the error names slice 3 (%r): %r" % (x, expected, messages[:500]))
    checks.expect(image.GetNumberOfPoints() == 0, "x = %g: no volume" % x)
    Delete(reader)

# 3. An ImagePositionPatient that is not numbers: named as such, not blamed on missing slices.
files = series("position_text")
with open(files[1], "rb") as f:
    data = f.read()
tag = data.index(b"\x20\x00\x32\x00DS")
length = struct.unpack("<H", data[tag + 6:tag + 8])[0]
patch(files[1], tag + 8, b"x" * length)
reader, image, messages = volume_reader(os.path.dirname(files[1]))
checks.expect("ImagePositionPatient (0020,0032)" in messages and "not three finite numbers" in messages,
              "an unparseable position is named: %r" % messages[:500])
checks.expect("missing" not in messages, "and not blamed on missing slices: %r" % messages[:500])
Delete(reader)

# 4. A slice cut in the middle of its header, inside a series: the gap names it.
files = series("cut_header")
with open(files[2], "rb") as f:
    data = f.read()
with open(files[2], "wb") as f:
    f.write(data[:data.index(b"\x28\x00\x10\x00") + 3])
reader, image, messages = volume_reader(os.path.dirname(files[2]))
checks.expect("malformed or truncated data set" in messages and os.path.basename(files[2]) in messages,
              "the damaged slice is named beside the gap: %r" % messages[:600])
Delete(reader)

# 4b. Slices cut inside their meta header, and just after it: refused by AngioFusion's own scan
#     (GDCM fails an assertion on both and ends the process), and named beside the gap.
for cut, expected in ((100 + 200, "truncated meta header"), (None, "malformed or truncated data set")):
    files = series("cut_%s" % (cut or "after_meta"))
    with open(files[2], "rb") as f:
        data = f.read()
    meta_end = data.index(b"\x08\x00")  # the first element after the meta group (0008,xxxx)
    with open(files[2], "wb") as f:
        f.write(data[:cut if cut else meta_end + 40])
    for path in (os.path.dirname(files[2]), files[2]):
        reader, image, messages = volume_reader(path)
        checks.expect(expected in messages and os.path.basename(files[2]) in messages,
                      "a slice cut at %s bytes is refused, named: %r" % (cut or "meta + 40", messages[:500]))
        checks.expect(image.GetNumberOfPoints() == 0, "no volume from a series with a cut slice")
        Delete(reader)

# 5. A file of zeros is not DICOM (not a plan or a report).
zeros = os.path.join(work, "zeros", "zeros.dcm")
os.makedirs(os.path.dirname(zeros))
with open(zeros, "wb") as f:
    f.write(bytes(4096))
reader, image, messages = volume_reader(zeros)
checks.expect("is not a DICOM file" in messages and "plans" not in messages,
              "a file of zeros is told it is not DICOM: %r" % messages[:400])
Delete(reader)

# 6. NIfTI: a NaN vox_offset is printed as NaN; a corrupt .nii.gz is corrupt, not short.
nifti = os.path.join(work, "valid.nii")
nibabel.save(nibabel.Nifti1Image(np.arange(24, dtype=np.int16).reshape(4, 3, 2), np.eye(4)), nifti)
with open(nifti, "rb") as f:
    header = bytearray(f.read())
nan_offset = os.path.join(work, "nan_offset.nii")
with open(nan_offset, "wb") as f:
    f.write(header[:108] + struct.pack("<f", float("nan")) + header[112:])
reader, image, messages = volume_reader(nan_offset)
checks.expect("vox_offset is nan" in messages and "-9223372036854775808" not in messages,
              "a NaN vox_offset is named: %r" % messages[:400])
Delete(reader)
compressed = gzip.compress(bytes(header))
corrupt = os.path.join(work, "corrupt.nii.gz")
with open(corrupt, "wb") as f:
    f.write(compressed[:12] + bytes(b ^ 0x5A for b in compressed[12:-8]) + compressed[-8:])
reader, image, messages = volume_reader(corrupt)
checks.expect("compressed data is corrupt" in messages and "too short" not in messages,
              "a corrupt .nii.gz is told so: %r" % messages[:400])
Delete(reader)

# 7. Angiograms: BitsAllocated 8 over 16-bit data, and a PixelData length of 0xFFFFFFF0.
xa = write_projection(os.path.join(work, "xa16.dcm"), np.arange(48, dtype=np.uint16).reshape(6, 8) * 100,
                      imager_pixel_spacing=(0.3, 0.3))
ds = pydicom.dcmread(xa)
ds.BitsAllocated, ds.BitsStored, ds.HighBit = 8, 8, 7
eight = os.path.join(work, "xa_bits8.dcm")
ds.save_as(eight)
reader, image, messages = angiogram_reader(eight)
checks.expect("BitsAllocated (0028,0100) or the image size does not match the pixel data" in messages,
              "8 bits allocated over 16-bit data is refused: %r" % messages[:500])
checks.expect(image.GetNumberOfPoints() == 0, "no angiogram from it")
Delete(reader)
huge = os.path.join(work, "xa_huge.dcm")
shutil.copy(xa, huge)
with open(huge, "rb") as f:
    at = pixel_data_length_at(f.read())
patch(huge, at, struct.pack("<I", 0xFFFFFFF0))
reader, image, messages = angiogram_reader(huge)
checks.expect("declares 4294967280 bytes" in messages, "the XA's PixelData length is named: %r" % messages[:400])
Delete(reader)
reader, image, messages = angiogram_reader(xa)
checks.expect(image.GetNumberOfPoints() == 48 and "rror" not in messages, "the valid XA still reads: %r" % messages[:300])
Delete(reader)

# 7b. Damaged files on which GDCM fails an assertion and ends the process: an RLE angiogram cut
#     inside its fragments, an angiogram cut inside an element after its pixel data, SamplesPerPixel
#     0, and an image attribute in another value representation. AngioFusion's scan refuses each,
#     naming what is wrong; both readers live on, with no image.
from pydicom.uid import RLELossless  # noqa: E402

ds = pydicom.dcmread(xa)
ds.compress(RLELossless)
rle = os.path.join(work, "xa_rle.dcm")
ds.save_as(rle)
ds = pydicom.dcmread(xa)
ds.DataSetTrailingPadding = bytes(16)
padded = os.path.join(work, "xa_padded.dcm")
ds.save_as(padded)
with open(xa, "rb") as f:
    native = f.read()
samples = native.index(b"\x28\x00\x02\x00US\x02\x00") + 8
spacing = native.index(b"\x18\x00\x64\x11DS")
damaged = {
    "xa_rle_cut.dcm": (open(rle, "rb").read()[:-10], "compressed PixelData (7FE0,0010) is cut short or malformed"),
    "xa_padded_cut.dcm": (open(padded, "rb").read()[:-5], "is cut short or malformed after its pixel data"),
    "xa_samples0.dcm": (native[:samples] + b"\x00\x00" + native[samples + 2:], "SamplesPerPixel (0028,0002) is 0"),
    "xa_spacing_tm.dcm": (native[:spacing + 4] + b"TM" + native[spacing + 6:],
                          "(0018,1164) the value representation 'TM' where DICOM has DS"),
}
for name, (data, expected) in damaged.items():
    path = os.path.join(work, "damaged", name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    for read in (angiogram_reader, volume_reader):
        reader, image, messages = read(path)
        checks.expect(expected in messages and image.GetNumberOfPoints() == 0,
                      "%s is refused by %s, named: %r" % (name, read.__name__, messages[:500]))
        Delete(reader)
for path in (rle, padded):
    reader, image, messages = angiogram_reader(path)
    checks.expect(image.GetNumberOfPoints() == 48 and "rror" not in messages,
                  "the whole %s still reads: %r" % (os.path.basename(path), messages[:300]))
    Delete(reader)

# A TIFF whose compression libtiff cannot decode is told so, not that it is a colour image.
tiff = os.path.join(work, "odd_compression.tif")
write_tiff(tiff, np.arange(48, dtype=np.uint16).reshape(6, 8))
with open(tiff, "rb") as f:
    data = f.read()
patch(tiff, data.index(struct.pack("<HHI", 259, 3, 1)) + 8, struct.pack("<H", 9999))
reader, image, messages = angiogram_reader(tiff)
checks.expect("TIFF compression 9999" in messages and "colour" not in messages,
              "an unknown TIFF compression is named: %r" % messages[:400])
Delete(reader)

# 8. A folder given to the Fiducial Reader is a folder.
reader, points, messages = made_with_messages(FiducialReader, FileName=work)
checks.expect("is a folder" in messages and "does not exist" not in messages,
              "a folder is told it is a folder: %r" % messages[:300])
Delete(reader)

# 9. Isotropic Resample and Gantry Tilt Correction on an empty volume: empty, and said.
empty = ProgrammableSource(OutputDataSetType="vtkImageData", Script="")
for name, make in (("Isotropic Resample", IsotropicResample), ("Gantry Tilt Correction", GantryTiltCorrection)):
    made = []
    messages = captured_messages(lambda: (made.append(make(Input=empty)), made[0].UpdatePipeline()))
    checks.expect("%s: the input volume is empty" % name in messages, "%s warns on an empty input: %r" % (name, messages[:300]))
    Delete(made[0])

shutil.rmtree(work, ignore_errors=True)
checks.finish()
