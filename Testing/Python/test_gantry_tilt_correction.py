"""Gantry Tilt Correction on the phantom written as tilted DICOM series (pydicom) at -25, -10, 0,
10 and 25 degrees: after correction every rod crossing lies within 0.25 voxel of its true position
(it would not without correction), the slice spacing is step . normal, tilt 0 is bit-identical,
and bad settings fail with a message."""
import math
import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_dicom_writer import write_series

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_tilt_")


def grid(image):
    d = np.array([[image.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    w, h, s = image.GetDimensions()
    voxels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(s, h, w)
    return np.array(image.GetOrigin()), np.array(image.GetSpacing()), d, voxels


def rod_errors(image, segments, covered):
    """Distance (voxels) between each rod's centroid in each slice and its true crossing, for the
    crossings `covered` (a function of the scanner point) says the acquired slices hold."""
    origin, spacing, d, voxels = grid(image)
    r, c = d[:, 0], d[:, 1]
    n = np.cross(r, c)
    k_axis = d[:, 2] * spacing[2]
    errors = []
    for a, b in segments:
        for k in range(voxels.shape[0]):
            plane = origin + k * k_axis
            denominator = np.dot(n, b - a)
            if abs(denominator) < 1e-9:
                continue
            t = np.dot(n, plane - a) / denominator
            if not 0.1 < t < 0.9:
                continue
            x = a + t * (b - a)
            if not covered(x):
                continue
            i, j = np.dot(r, x - origin) / spacing[0], np.dot(c, x - origin) / spacing[1]
            i0, j0 = int(round(i)), int(round(j))
            if not (6 <= i0 < voxels.shape[2] - 6 and 6 <= j0 < voxels.shape[1] - 6):
                continue
            # Rods stand in air (-1000 HU): the excess over air weighs each voxel by its rod fraction.
            window = np.maximum(voxels[k, j0 - 5:j0 + 6, i0 - 5:i0 + 6].astype(np.float64) + 1000.0, 0.0)
            if window.sum() <= 0:
                errors.append(np.inf)
                continue
            jj, ii = np.mgrid[j0 - 5:j0 + 6, i0 - 5:i0 + 6]
            errors.append(math.hypot((window * ii).sum() / window.sum() - i, (window * jj).sum() / window.sum() - j))
    return np.array(errors)


def skull_errors(image, frame_from_scanner, ellipsoid):
    """Distance (voxels) along rows between the skull's outer surface in the image (the 620 HU
    midpoint between scalp and bone) and the truth's ellipsoid, where rows cross it steeply."""
    origin, spacing, d, voxels = grid(image)
    centre, semi, axes = ellipsoid[:3], ellipsoid[3:6], ellipsoid[6:].reshape(3, 3)
    R, T = frame_from_scanner[:3, :3], frame_from_scanner[:3, 3]
    errors = []
    for k in range(8, voxels.shape[0] - 8, 4):
        for j in range(20, voxels.shape[1] - 20, 6):
            start = origin + d @ np.array([0.0, j * spacing[1], k * spacing[2]])
            # Row in the ellipsoid's unit-sphere coordinates: q(s) = q0 + s qd, s in mm along r.
            q0 = (axes.T @ (R @ start + T - centre)) / semi
            qd = (axes.T @ (R @ d[:, 0])) / semi
            a, b, c = qd @ qd, q0 @ qd, q0 @ q0 - 1.0
            disc = b * b - a * c
            if disc <= 0:
                continue
            for s in ((-b - math.sqrt(disc)) / a, (-b + math.sqrt(disc)) / a):
                q = q0 + s * qd
                normal = axes @ (q / semi)  # gradient direction in frame axes
                if abs(np.dot(normal / np.linalg.norm(normal), R @ d[:, 0])) < 0.7:
                    continue  # the row grazes the surface
                i = s / spacing[0]
                i0 = int(math.floor(i))
                if not 4 <= i0 < voxels.shape[2] - 5:
                    continue
                profile = voxels[k, j, i0 - 3:i0 + 5].astype(np.float64)
                found = None
                for m in range(len(profile) - 1):
                    lo, hi = profile[m], profile[m + 1]
                    if (lo - 620.0) * (hi - 620.0) <= 0 and lo != hi and max(lo, hi) > 900 and min(lo, hi) < 400:
                        x = i0 - 3 + m + (620.0 - lo) / (hi - lo)
                        if found is None or abs(x - i) < abs(found - i):
                            found = x
                if found is not None:
                    errors.append(abs(found - i))
    return np.array(errors)


for tilt in (-25.0, -10.0, 0.0, 10.0, 25.0):
    phantom = StereotacticPhantom(GenerateAngiograms=0, GantryTilt=tilt, NumberOfSlices=40,
                                  SliceSpacing=2.0, SliceThickness=2.0)
    volume = servermanager.Fetch(phantom, idx=0)
    truth = servermanager.Fetch(phantom, idx=5)
    segments = []
    for row in range(truth.GetNumberOfRows()):
        if truth.GetColumnByName("Kind").GetValue(row) == "Rod":
            get = lambda names: np.array([truth.GetColumnByName(nm).GetValue(row) for nm in names])
            segments.append((get(("ScannerX", "ScannerY", "ScannerZ")), get(("ScannerEndX", "ScannerEndY", "ScannerEndZ"))))
    origin, spacing, d, hu = grid(volume)
    frame_from_scanner = np.array([volume.GetFieldData().GetArray("FrameFromScanner").GetComponent(0, n) for n in range(16)]).reshape(4, 4)
    regions = volume.GetFieldData().GetAbstractArray("RegionNames")
    shapes = volume.GetFieldData().GetArray("RegionEllipsoids")
    skull = [np.array([shapes.GetComponent(r_, n) for n in range(15)]) for r_ in range(regions.GetNumberOfValues())
             if regions.GetValue(r_) == "Skull"][0]
    inverse = np.linalg.inv(d @ np.diag(spacing))

    def covered(x, origin=origin, inverse=inverse, shape=hu.shape):
        i, j, k = inverse @ (x - origin)
        return 5 <= i <= shape[2] - 6 and 5 <= j <= shape[1] - 6

    positions = [origin + d @ np.array([0.0, 0.0, k * spacing[2]]) for k in range(hu.shape[0])]
    folder = os.path.join(work, "tilt_%+03d" % int(tilt))
    write_series(folder, hu.astype(np.float64), d[:, 0], d[:, 1], positions, (spacing[1], spacing[0]),
                 slice_thickness=2.0, rescale=(1.0, -1024.0))
    Delete(phantom)

    reader = MedicalVolumeReader(FileName=folder)
    corrected = GantryTiltCorrection(Input=reader)
    corrected.UpdatePipeline()
    raw = servermanager.Fetch(reader)
    out = servermanager.Fetch(corrected)
    o_origin, o_spacing, o_d, o_voxels = grid(out)
    t = math.radians(tilt)
    checks.near(o_spacing[2], 2.0 * math.cos(t), 1e-5, "tilt %g: slice spacing is step . normal" % tilt)
    checks.expect(np.abs(o_d.T @ o_d - np.eye(3)).max() < 1e-9, "tilt %g: the output grid is orthonormal" % tilt)
    errors = rod_errors(out, segments, covered)
    checks.expect(errors.size > 100, "tilt %g: %d rod crossings measured" % (tilt, errors.size))
    worst = errors.max() if errors.size else np.inf
    print("tilt %+5.1f: %d rod crossings, worst %.3f voxel, mean %.3f" % (tilt, errors.size, worst, errors.mean()))
    checks.expect(worst <= 0.25, "tilt %g: rods within 0.25 voxel after correction (worst %.3f)" % (tilt, worst))
    boundary = skull_errors(out, frame_from_scanner, skull)
    print("tilt %+5.1f: %d skull boundary crossings, worst %.3f voxel, mean %.3f"
          % (tilt, boundary.size, boundary.max() if boundary.size else np.inf, boundary.mean() if boundary.size else np.inf))
    checks.expect(boundary.size > 100, "tilt %g: skull boundary measured" % tilt)
    checks.expect(boundary.size and boundary.max() <= 0.25,
                  "tilt %g: the skull's outer surface within 0.25 voxel (worst %.3f)" % (tilt, boundary.max() if boundary.size else np.inf))
    if tilt != 0:
        # The same stack taken as if untilted puts the rods far off: the correction matters.
        naive = out.NewInstance()
        naive.DeepCopy(raw)
        naive.SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1)
        naive.SetSpacing(raw.GetSpacing()[0], raw.GetSpacing()[1], 2.0 * math.cos(t))
        naive_errors = rod_errors(naive, segments, covered)
        checks.expect(naive_errors.size == 0 or np.nanmax(naive_errors[np.isfinite(naive_errors)]) > 1.0,
                      "tilt %g: without correction the rods are more than a voxel off" % tilt)
    else:
        r_origin, r_spacing, r_d, r_voxels = grid(raw)
        checks.expect(np.array_equal(o_voxels, r_voxels), "tilt 0: the voxels are bit-identical")
        checks.expect(np.array_equal(o_origin, r_origin) and np.array_equal(o_spacing, r_spacing) and np.array_equal(o_d, r_d),
                      "tilt 0: the geometry is unchanged")
    Delete(corrected)
    Delete(reader)

# Extents: padding keeps every voxel, cropping keeps only fully covered ones.
reader = MedicalVolumeReader(FileName=os.path.join(work, "tilt_+25"))
sizes = {}
for mode in ("Keep Grid", "Crop To Data", "Pad To Data"):
    f = GantryTiltCorrection(Input=reader, OutputExtent=mode)
    f.UpdatePipeline()
    sizes[mode] = servermanager.Fetch(f).GetDimensions()
    Delete(f)
checks.expect(sizes["Crop To Data"][1] < sizes["Keep Grid"][1] < sizes["Pad To Data"][1],
              "crop < keep < pad along the tilted axis: %s" % sizes)

# A user-given tilt on an untilted-looking volume matches the geometric one.
f = GantryTiltCorrection(Input=reader)
f.UpdatePipeline()
geometric = grid(servermanager.Fetch(f))
Delete(f)
raw = servermanager.Fetch(reader)
flat = TrivialProducer()
stacked = raw.NewInstance()
stacked.DeepCopy(raw)
stacked.SetDirectionMatrix(1, 0, 0, 0, math.cos(math.radians(25)), -math.sin(math.radians(25)), 0, math.sin(math.radians(25)), math.cos(math.radians(25)))
flat.GetClientSideObject().SetOutput(stacked)
user = GantryTiltCorrection(Input=flat, UserTilt=1, TiltAngle=25.0, TiltAxis="Rows")
user.UpdatePipeline()
mine = grid(servermanager.Fetch(user))
checks.expect(np.abs(mine[3] - geometric[3]).max() < 1e-2, "a user tilt reproduces the geometric correction")

# Bad input.
for change, expected in ((dict(UserTilt=1, TiltAngle=85.0), "TiltAngle"),):
    def run():
        g = GantryTiltCorrection(Input=reader, **change)
        g.UpdatePipeline()
    text = captured_messages(run)
    checks.expect(expected in text, "%s: the error names %s; got %r" % (change, expected, text[:200]))

shutil.rmtree(work, ignore_errors=True)
checks.finish()
