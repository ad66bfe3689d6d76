"""Frame Localization: time and accuracy on the Stereotactic Phantom (several acquisitions, 1 and 2
threads) and on the real head CT with the phantom frame's rods written in (partial volume), with the
point-pair fit of the same sections timed beside VTK's vtkLandmarkTransform in the same run.

Run: pvpython Testing/Benchmarks/localization_benchmark.py [--repeats N]   (or ./run bench)
"""
import json
import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools, vtkStringArray
from vtkmodules.vtkCommonTransforms import vtkLandmarkTransform

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, field_matrix, head_ct, image_from_array, insert_rods, labelled_points, pose_error, source_of  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

parser = benchmark_parser("accepted for ./run bench; nothing here renders")
parser.add_argument("--repeats", type=int, default=3)
args = parse_and_load_plugin(parser, globals())


def localize(source, repeats, threads=2, **props):
    """(best wall time s, residual RMS mm, sections used, frame-from-scanner, filter)."""
    vtkSMPTools.Initialize(threads)
    f = FrameLocalization(Input=source, **props)
    f.UpdatePipeline()

    algorithm = f.GetClientSideObject()

    def run():
        algorithm.Modified()
        algorithm.Update()
    seconds, _ = best_of(run, repeats)
    fd = servermanager.Fetch(f, idx=1).GetFieldData()
    return (seconds, fd.GetArray("RMSResidual").GetValue(0), int(fd.GetArray("SectionsUsed").GetValue(0)),
            field_matrix(fd, "FrameFromScanner", 4, 4), f)


def report(name, dims, seconds, residual, used, found, truth):
    worst, angle = pose_error(found, truth)
    print("%-34s %-13s %8.0f %9.3f %8d %10.3f %9.4f" % (name, "x".join(map(str, dims)), seconds * 1e3,
                                                      residual, used, worst, angle))


print("Frame Localization, %d threads available" % os.cpu_count())
print("%-34s %-13s %8s %9s %8s %10s %9s" % ("case", "volume", "ms", "RMS mm", "sections", "frame mm",
                                            "frame deg"))
cases = [
    ("phantom CT, noise 20 HU", dict(Modality="CT", NoiseStandardDeviation=20)),
    ("phantom CT, 1 thread", dict(Modality="CT", NoiseStandardDeviation=20)),
    ("phantom CT, gantry tilt 15", dict(Modality="CT", GantryTilt=15, NoiseStandardDeviation=20)),
    ("phantom CT, 3 mm slices", dict(Modality="CT", SliceSpacing=3, SliceThickness=3, NumberOfSlices=43,
                                     NoiseStandardDeviation=20)),
    ("phantom CT, noise 200 HU", dict(Modality="CT", NoiseStandardDeviation=200)),
    ("phantom CT, 512x512 0.5 mm", dict(Modality="CT", SliceDimensions=[512, 512], PixelSpacing=[0.5, 0.5],
                                        NoiseStandardDeviation=20)),
    ("phantom MR, noise 15", dict(Modality="MR", NoiseStandardDeviation=15)),
]
pairs_source = None
for name, props in cases:
    phantom = StereotacticPhantom(GenerateAngiograms=0, **props)
    image = servermanager.Fetch(phantom)
    truth = field_matrix(image.GetFieldData(), "FrameFromScanner", 4, 4)
    seconds, residual, used, found, f = localize(phantom, args.repeats, threads=1 if "1 thread" in name else 2)
    report(name, image.GetDimensions(), seconds, residual, used, found, truth)
    if pairs_source is None:
        pairs_source = servermanager.Fetch(f, idx=1)
    Delete(f)
    Delete(phantom)

# The real head CT with the phantom frame's CT rods written in at 2200 HU (aluminium).
values, spacing = head_ct()
model = json.loads(image.GetFieldData().GetAbstractArray("FrameModel").GetValue(0))
head = np.argwhere(values > -300)
centre = head.mean(axis=0)[::-1] * spacing
angles = [math.radians(a) for a in (2.0, -1.5, 3.0)]
cx, sx, cy, sy, cz, sz = (math.cos(angles[0]), math.sin(angles[0]), math.cos(angles[1]), math.sin(angles[1]),
                          math.cos(angles[2]), math.sin(angles[2]))
rotation = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]) \
    @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
scanner_from_frame = np.eye(4)
scanner_from_frame[:3, :3] = rotation
scanner_from_frame[:3, 3] = centre + [0.7, -0.4, 0.3]
ct_rods = [l for l in model["localizers"] if "CT" in l["modalities"]]
insert_rods(values, spacing, scanner_from_frame, ct_rods, 2200.0)
real = image_from_array(values, spacing, name="HU")
modality = vtkStringArray()
modality.SetName("Modality")
modality.InsertNextValue("CT")
real.GetFieldData().AddArray(modality)
producer = source_of(real)
seconds, residual, used, found, f = localize(producer, args.repeats, FrameModel="AngioFusionPhantom")
report("head CT + phantom rods", real.GetDimensions(), seconds, residual, used, found,
       np.linalg.inv(scanner_from_frame))

# The point-pair part alone: the used diagonal sections of the default phantom case, fitted by
# AngioFusion's Landmark Registration and by vtkLandmarkTransform (rigid), 200 times each.
pd = pairs_source.GetPointData()
rod, used_flag = pd.GetAbstractArray("Rod"), pd.GetArray("Used")
scanner = vtk_to_numpy(pd.GetArray("ScannerPosition"))
model_points = vtk_to_numpy(pd.GetArray("ModelPosition"))
keep = [i for i in range(pairs_source.GetNumberOfPoints()) if rod.GetValue(i) == "diagonal" and used_flag.GetValue(i)]


def labelled(points):
    poly = labelled_points([points[i] for i in keep], ["S%04d" % n for n in range(len(keep))])
    return source_of(poly), poly.GetPoints()


moving, moving_points = labelled(scanner)
fixed, fixed_points = labelled(model_points)
registration = LandmarkRegistration(Input=moving, Fixed=fixed)
registration.UpdatePipeline()


ours_algorithm = registration.GetClientSideObject()


def ours():
    ours_algorithm.Modified()
    ours_algorithm.Update()


landmark = vtkLandmarkTransform()
landmark.SetModeToRigidBody()
landmark.SetSourceLandmarks(moving_points)
landmark.SetTargetLandmarks(fixed_points)


def theirs():
    landmark.Modified()
    landmark.Update()


ours_s, _ = best_of(lambda: [ours() for _ in range(200)], 1)
theirs_s, _ = best_of(lambda: [theirs() for _ in range(200)], 1)
a = field_matrix(servermanager.Fetch(registration).GetFieldData(), "FixedFromMoving", 4, 4)
m = landmark.GetMatrix()
b = np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])
fitted = scanner[keep] @ a[:3, :3].T + a[:3, 3]
fre = math.sqrt(np.mean(np.sum((fitted - model_points[keep]) ** 2, axis=1)))
print()
print("Point-pair fit of %d diagonal sections (rigid), 200 fits each:" % len(keep))
print("  AngioFusion Landmark Registration (with table, FRE, TRE): %.3f ms per fit, FRE %.4f mm" % (ours_s / 200 * 1e3, fre))
print("  vtkLandmarkTransform (rigid):                           %.3f ms per fit" % (theirs_s / 200 * 1e3))
print("  largest difference of the two matrices: %.2e; ratio %.1fx" % (np.abs(a - b).max(), ours_s / theirs_s))
