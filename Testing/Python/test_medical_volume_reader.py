"""The Medical Volume Reader gives the geometry and voxel values that nibabel and pydicom report
for their own test files, keeps the shear of gantry-tilted series written here with pydicom, reads
any part of a volume it is asked for (ParaView's pieces) with the same values, and refuses bad
input with a message naming what is wrong."""
import math
import os
import shutil
import struct
import tempfile

import nibabel
import numpy as np
import pydicom
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, made_with_messages, parse_args
from af_dicom_writer import write_series

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_reader_")
LPS = np.diag([-1.0, -1.0, 1.0])
NIBABEL = os.path.join(os.path.dirname(nibabel.__file__), "tests", "data")
PYDICOM = os.path.join(os.path.dirname(pydicom.__file__), "data", "test_files")


def read(path, **properties):
    return made_with_messages(MedicalVolumeReader, FileName=path, **properties)


def geometry(image):
    d = np.array([[image.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    return np.array(image.GetOrigin()), np.array(image.GetSpacing()), d


def values(image):
    w, h, s = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetArray("Intensity")).reshape(s, h, w)


# NIfTI against nibabel: the affine (ijk -> LPS) and the scaled voxels of the first volume.
for name in ("anatomical.nii", "functional.nii", "example4d.nii.gz", "example_nifti2.nii.gz",
             "standard.nii.gz", "reoriented_anat_moved.nii"):
    path = os.path.join(NIBABEL, name)
    reader, image, messages = read(path)
    reference = nibabel.load(path)
    affine = LPS @ reference.affine[:3]
    origin, spacing, direction = geometry(image)
    checks.expect(image.GetDimensions() == tuple(reference.shape[:3]), "%s: dimensions" % name)
    checks.expect(np.abs(origin - affine[:, 3]).max() < 1e-4, "%s: origin %s vs nibabel %s" % (name, origin, affine[:, 3]))
    checks.expect(np.abs(direction * spacing - affine[:, :3]).max() < 1e-4, "%s: direction x spacing" % name)
    data = np.asanyarray(reference.dataobj, dtype=np.float64)
    first = data if data.ndim == 3 else data[..., 0]
    ours = values(image).transpose(2, 1, 0)
    checks.expect(np.abs(ours - first).max() <= 1e-5 * max(1.0, np.abs(first).max()), "%s: voxel values" % name)
    times = reader.TimestepValues
    expected_times = reference.shape[3] if len(reference.shape) > 3 else 0
    checks.expect(len(times) == expected_times if expected_times else not times,
                  "%s: %d time steps for a %dD file" % (name, len(times), len(reference.shape)))
    Delete(reader)

# DICOM against pydicom, one file per folder.
for name in ("CT_small.dcm", "MR_small.dcm", "MR_small_bigendian.dcm", "MR_small_implicit.dcm", "MR_small_RLE.dcm"):
    folder = os.path.join(work, name[:-4])
    os.makedirs(folder)
    shutil.copy(os.path.join(PYDICOM, name), folder)
    reader, image, messages = read(os.path.join(folder, name))
    ds = pydicom.dcmread(os.path.join(folder, name))
    origin, spacing, direction = geometry(image)
    checks.expect(np.abs(origin - np.array(ds.ImagePositionPatient, float)).max() < 1e-4, "%s: origin is IPP" % name)
    iop = np.array(ds.ImageOrientationPatient, float)
    checks.expect(np.abs(direction[:, 0] - iop[:3]).max() < 1e-5 and np.abs(direction[:, 1] - iop[3:]).max() < 1e-5,
                  "%s: direction is IOP" % name)
    checks.expect(abs(spacing[0] - float(ds.PixelSpacing[1])) < 1e-6 and abs(spacing[1] - float(ds.PixelSpacing[0])) < 1e-6,
                  "%s: spacing is PixelSpacing (column, row)" % name)
    expected = ds.pixel_array.astype(np.float64) * float(getattr(ds, "RescaleSlope", 1)) + float(getattr(ds, "RescaleIntercept", 0))
    checks.expect(np.abs(values(image)[0] - expected).max() < 1e-3, "%s: rescaled values match pydicom" % name)
    modality = image.GetFieldData().GetAbstractArray("Modality").GetValue(0)
    checks.expect(modality == ds.Modality, "%s: modality %s" % (name, modality))
    Delete(reader)

# A gantry-tilted series written here: the reader keeps the shear and reports the tilt.
rng = np.random.default_rng(3)
volume = rng.integers(-1000, 2000, size=(12, 20, 24)).astype(np.float64)
for tilt in (-25.0, -10.0, 0.0, 10.0, 25.0):
    t = math.radians(tilt)
    row = np.array([1.0, 0.0, 0.0])
    column = np.array([0.0, math.cos(t), math.sin(t)])
    start = np.array([-100.0, -80.0, 1000.0])  # far from the origin on purpose
    positions = [start + np.array([0.0, 0.0, 2.5 * k]) for k in range(volume.shape[0])]
    folder = os.path.join(work, "tilt_%+03d" % int(tilt))
    files = write_series(folder, volume, row, column, positions, (0.9, 0.8))
    # Open a middle file: the reader reads the whole series it belongs to.
    reader, image, messages = read(files[5])
    origin, spacing, direction = geometry(image)
    checks.expect(np.abs(origin - start).max() < 1e-4, "tilt %g: origin is the lowest slice's position" % tilt)
    checks.expect(np.abs(spacing - [0.8, 0.9, 2.5]).max() < 1e-6, "tilt %g: spacing %s" % (tilt, spacing))
    checks.expect(np.abs(direction[:, 1] - column).max() < 1e-6 and np.abs(direction[:, 2] - [0, 0, 1]).max() < 1e-9,
                  "tilt %g: the grid is sheared, k along the table" % tilt)
    checks.near(reader.GetPropertyValue("GantryTiltInfo"), abs(tilt), 1e-4, "tilt %g: reported tilt" % tilt)
    checks.near(image.GetFieldData().GetArray("GantryTilt").GetValue(0), abs(tilt), 1e-4, "tilt %g: tilt field" % tilt)
    checks.expect(np.abs(np.array(reader.GetPropertyValue("SliceStepInfo")) - [0, 0, 2.5]).max() < 1e-6,
                  "tilt %g: slice step" % tilt)
    checks.expect(np.array_equal(values(image), volume), "tilt %g: voxels in slice order" % tilt)
    Delete(reader)

# A folder with two series: a warning, the list of series, and the choice of one.
mixed = os.path.join(work, "two_series")
write_series(mixed, volume[:4], [1, 0, 0], [0, 1, 0], [[0, 0, 3.0 * k] for k in range(4)], (1, 1), description="first",
             prefix="first")
write_series(mixed, volume[:6, :10, :10] + 7, [1, 0, 0], [0, 1, 0], [[0, 0, 2.0 * k] for k in range(6)], (1, 1),
             description="second", prefix="second")
reader, image, messages = read(mixed)
checks.expect("2 series" in messages, "a folder of two series warns; got %r" % messages[:200])
uids = reader.GetPropertyValue("SeriesUIDList")
checks.expect(len(uids) == 3 and uids[0] == "Automatic", "the series are listed after 'Automatic': %s" % uids)
second = [u for u, d in zip(uids[1:], reader.GetPropertyValue("SeriesDescriptions")[1:]) if "second" in d]
reader.SeriesUID = second[0]
reader.UpdatePipeline()
checks.expect(servermanager.Fetch(reader).GetDimensions() == (10, 10, 6), "SeriesUID chooses the second series")
Delete(reader)

# A folder holding every pydicom test file (compressed, colour, multi-frame, plans, segmentations,
# deliberately broken files): listing it and reading each series never crashes; each series
# either loads or stops with a message.
everything = os.path.join(work, "everything")
os.makedirs(everything)
for name in os.listdir(PYDICOM):
    if name.endswith(".dcm"):
        shutil.copy(os.path.join(PYDICOM, name), everything)
reader, image, messages = read(everything)
uids = reader.GetPropertyValue("SeriesUIDList")[1:]
checks.expect(len(uids) >= 10, "the scan lists the folder's %d image series" % len(uids))
loaded = 0
for uid in uids:
    reader.SeriesUID = uid
    text = captured_messages(lambda: reader.UpdatePipeline())
    ok = reader.GetDataInformation().GetNumberOfPoints() > 0
    loaded += ok
    checks.expect(ok or "Medical Volume Reader:" in text, "series %s loads or says why (%r)" % (uid, text[:150]))
checks.expect(loaded >= 3, "the CT and MR series among them load (%d)" % loaded)
Delete(reader)

# Bad input: each fails with a message naming the problem, and the output is empty.
bad = os.path.join(work, "bad")
os.makedirs(bad)
gap = os.path.join(bad, "gap")
files = write_series(gap, volume[:6], [1, 0, 0], [0, 1, 0], [[0, 0, 2.0 * k] for k in range(6)], (1, 1))
os.remove(files[3])
nifti = os.path.join(NIBABEL, "anatomical.nii")
with open(nifti, "rb") as f:
    anatomical = f.read()
truncated = os.path.join(bad, "truncated.nii")
with open(truncated, "wb") as f:
    f.write(anatomical[:len(anatomical) // 2])
order = "<" if struct.unpack("<i", anatomical[:4])[0] == 348 else ">"  # the file's byte order
huge = os.path.join(bad, "huge.nii")
header = bytearray(anatomical[:352])
struct.pack_into(order + "8h", header, 40, 3, 30000, 30000, 30000, 1, 1, 1, 1)
with open(huge, "wb") as f:
    f.write(bytes(header))
nan_spacing = os.path.join(bad, "nan_spacing.nii")
header = bytearray(anatomical)
struct.pack_into(order + "h", header, 252, 0)  # qform_code
struct.pack_into(order + "h", header, 254, 0)  # sform_code
struct.pack_into(order + "f", header, 80, float("nan"))
with open(nan_spacing, "wb") as f:
    f.write(bytes(header))
plan = os.path.join(bad, "plan")
os.makedirs(plan)
shutil.copy(os.path.join(PYDICOM, "rtplan.dcm"), plan)
truncated_dicom = os.path.join(bad, "truncated_dicom")
os.makedirs(truncated_dicom)
shutil.copy(os.path.join(PYDICOM, "MR_truncated.dcm"), truncated_dicom)
cases = [
    (files[0], "missing between"),
    (truncated, "truncated"),
    (huge, "GiB"),
    (nan_spacing, "pixdim[1]"),
    (os.path.join(plan, "rtplan.dcm"), "not a DICOM image"),
    (os.path.join(truncated_dicom, "MR_truncated.dcm"), "truncated"),
    (os.path.join(bad, "no_such_file.nii"), "does not exist"),
    (bad + "/empty_folder", "does not exist"),
]
os.makedirs(os.path.join(bad, "empty"))
cases.append((os.path.join(bad, "empty"), "no DICOM image series"))
# Attributes ITK would silently replace (a spacing of 1 mm, an identity orientation, a slope of
# 1, an intercept of 0): each is refused, naming the attribute.
hostile = {
    "slope_zero": ("RescaleSlope", "0", "RescaleSlope"),
    "slope_nan": ("RescaleSlope", "NaN", "RescaleSlope"),
    "intercept_nan": ("RescaleIntercept", "NaN", "RescaleIntercept"),
    "spacing_zero": ("PixelSpacing", ["0", "0"], "PixelSpacing"),
    "spacing_nan": ("PixelSpacing", ["NaN", "1"], "PixelSpacing"),
    "spacing_missing": ("PixelSpacing", None, "PixelSpacing (0028,0030) is missing"),
    "orientation_zero": ("ImageOrientationPatient", ["0"] * 6, "ImageOrientationPatient"),
    "orientation_parallel": ("ImageOrientationPatient", ["1", "0", "0", "1", "0", "0"], "orthogonal unit"),
    "orientation_nan": ("ImageOrientationPatient", ["NaN", "0", "0", "0", "1", "0"], "ImageOrientationPatient"),
}
for name, (keyword, value, expected) in hostile.items():
    series = write_series(os.path.join(bad, name), volume[:3], [1, 0, 0], [0, 1, 0],
                          [[0, 0, 2.0 * k] for k in range(3)], (1, 1))
    for path in series:
        ds = pydicom.dcmread(path)
        if value is None:
            delattr(ds, keyword)
        else:
            ds.data_element(keyword).value = value
        ds.save_as(path)
    cases.append((series[0], expected))
# A slice whose sequences nest 100,000 deep (GDCM's recursive reader overflows its stack on it):
# the header scan refuses it before GDCM sees it.
def element(group, number, vr, value):
    value += b" " * (len(value) % 2)
    return struct.pack("<HH", group, number) + vr + struct.pack("<H", len(value)) + value


nested_folder = os.path.join(bad, "nested")
os.makedirs(nested_folder)
nested = bytearray(128) + b"DICM" + element(0x0002, 0x0010, b"UI", b"1.2.840.10008.1.2.1")
nested += element(0x0008, 0x0016, b"UI", b"1.2.840.10008.5.1.4.1.1.2") + element(0x0008, 0x0060, b"CS", b"CT")
opening = struct.pack("<HH", 0x0008, 0x1140) + b"SQ" + struct.pack("<HIHHI", 0, 0xFFFFFFFF, 0xFFFE, 0xE000, 0xFFFFFFFF)
nested += opening * 100000 + struct.pack("<HHIHHI", 0xFFFE, 0xE00D, 0, 0xFFFE, 0xE0DD, 0) * 100000
nested += struct.pack("<HH", 0x7FE0, 0x0010) + b"OW" + struct.pack("<HI", 0, 2) + bytes(2)
with open(os.path.join(nested_folder, "nested.dcm"), "wb") as f:
    f.write(bytes(nested))
cases.append((os.path.join(nested_folder, "nested.dcm"), "nests sequences more than 16 deep"))
checks.refused(read, cases)

# Sub-extents (ParaView's pieces on MPI ranks): a reader asked for part of the volume reads that
# part, with the values nibabel reads there (NIfTI, plain and compressed) and the values written
# there (a DICOM series written with pydicom): slabs of slices, rows and columns, one voxel.
def read_extent(path, extent):
    algorithm = MedicalVolumeReader(FileName=path).GetClientSideObject()
    algorithm.UpdateInformation()
    algorithm.UpdateExtent(extent)
    return algorithm.GetOutput()


for name in ("anatomical.nii", "standard.nii.gz"):
    path = os.path.join(NIBABEL, name)
    data = np.asanyarray(nibabel.load(path).dataobj, dtype=np.float64)
    nx, ny, nz = data.shape[:3]
    for e in [(0, nx - 1, 0, ny - 1, nz // 2, nz - 1), (0, nx - 1, ny // 3, ny - 1, 0, nz - 1),
              (1, nx - 2, 1, ny - 2, 1, nz - 2), (nx - 1, nx - 1, 0, 0, nz - 1, nz - 1)]:
        image = read_extent(path, e)
        block = data[e[0]:e[1] + 1, e[2]:e[3] + 1, e[4]:e[5] + 1]
        got = values(image).transpose(2, 1, 0) if image.GetNumberOfPoints() else None
        checks.expect(image.GetExtent() == e and got is not None and got.shape == block.shape
                      and np.abs(got - block).max() <= 1e-5 * max(1.0, np.abs(block).max()),
                      "%s: the extent %s read alone holds nibabel's values there (got extent %s)"
                      % (name, e, image.GetExtent()))
    empty = read_extent(path, (0, -1, 0, -1, 0, -1))
    checks.expect(empty.GetNumberOfPoints() == 0, "%s: an empty extent reads nothing" % name)
rng = np.random.default_rng(11)
slab_hu = np.round(rng.normal(100.0, 300.0, size=(7, 12, 10)))
slab_series = write_series(os.path.join(work, "slabs"), slab_hu, [1, 0, 0], [0, 1, 0],
                           [[0.0, 0.0, 1.5 * k] for k in range(7)], (0.8, 0.7))
for e in [(0, 9, 0, 11, 2, 4), (3, 7, 5, 11, 0, 6), (9, 9, 11, 11, 6, 6)]:
    image = read_extent(slab_series[0], e)
    block = slab_hu[e[4]:e[5] + 1, e[2]:e[3] + 1, e[0]:e[1] + 1]
    got = values(image) if image.GetNumberOfPoints() else None
    checks.expect(image.GetExtent() == e and got is not None and got.shape == block.shape
                  and np.abs(got - block).max() <= 1e-3,
                  "DICOM series: the extent %s read alone holds the written values there (got extent %s)"
                  % (e, image.GetExtent()))

shutil.rmtree(work, ignore_errors=True)
checks.finish()
