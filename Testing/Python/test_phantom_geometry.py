"""The phantom's volume carries its true geometry, its truth matches its properties, and every
pellet's centroid in the simulated angiograms lies within 0.05 px of P applied to its position."""
import math

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, load_plugin, matrix, parse_args
from af_measure import image_array, pellet_centroid_errors, pellets_from_truth

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()


def rotation_xyz(degrees):
    """R = Rz Ry Rx, as the documentation of FrameRotation says, written independently here."""
    ax, ay, az = [math.radians(a) for a in degrees]
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    return rz @ ry @ rx


# Volume geometry, untilted and tilted.
for tilt in (0.0, 17.0):
    phantom = StereotacticPhantom(SliceDimensions=[128, 120], PixelSpacing=[1.5, 1.5],
                                  NumberOfSlices=30, SliceSpacing=3.0, SliceThickness=3.0,
                                  GantryTilt=tilt, GenerateAngiograms=0,
                                  FrameRotation=[4.0, -3.0, 20.0], FrameTranslation=[10.0, -20.0, 35.0])
    volume = servermanager.Fetch(phantom)
    checks.expect(volume.GetDimensions() == (128, 120, 30), "dimensions follow the properties")
    checks.expect(volume.GetSpacing() == (1.5, 1.5, 3.0), "spacing follows the properties")
    d = np.array([[volume.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    t = math.radians(tilt)
    expected = np.array([[1, 0, 0], [0, math.cos(t), 0], [0, math.sin(t), 1]])
    checks.expect(np.abs(d - expected).max() < 1e-12, "direction at tilt %g: %s" % (tilt, d.tolist()))
    centre = np.array(volume.GetOrigin()) + d @ (np.array(volume.GetSpacing()) * (np.array(volume.GetDimensions()) - 1) / 2)
    checks.expect(np.linalg.norm(centre) < 1e-9, "the grid is centred on the scanner origin")
    fd = volume.GetFieldData()
    checks.near(fd.GetArray("GantryTilt").GetValue(0), tilt, 1e-12, "GantryTilt field")
    scanner_from_frame = matrix(fd, "ScannerFromFrame", 4, 4)
    checks.expect(np.abs(scanner_from_frame[:3, :3] - rotation_xyz([4.0, -3.0, 20.0])).max() < 1e-12,
                  "ScannerFromFrame rotation follows FrameRotation")
    checks.expect(np.abs(scanner_from_frame[:3, 3] - [10.0, -20.0, 35.0]).max() < 1e-12,
                  "ScannerFromFrame translation follows FrameTranslation")
    frame_from_scanner = matrix(fd, "FrameFromScanner", 4, 4)
    checks.expect(np.abs(frame_from_scanner @ scanner_from_frame - np.eye(4)).max() < 1e-12,
                  "FrameFromScanner inverts ScannerFromFrame")
    intensity = vtk_to_numpy(volume.GetPointData().GetArray("Intensity"))
    labels = vtk_to_numpy(volume.GetPointData().GetArray("TissueLabel"))
    checks.expect(intensity.min() == -1000.0 and intensity.max() > 1500.0, "CT range spans air to rods")
    checks.expect(set(np.unique(labels)) >= {0, 1, 2, 3, 4, 6, 7}, "air, scalp, skull, brain, ventricles, vessels and rods are sampled")
    Delete(phantom)

# Rods in the volume: the brightest voxels lie on the truth's rod segments, mapped to the scanner.
phantom = StereotacticPhantom(GenerateAngiograms=0, GantryTilt=-12.0, FrameRotation=[0, 0, 15])
volume = servermanager.Fetch(phantom)
truth = servermanager.Fetch(phantom, idx=5)
labels = vtk_to_numpy(volume.GetPointData().GetArray("TissueLabel"))
dims = volume.GetDimensions()
rod_voxels = np.nonzero(labels == 7)[0]
checks.expect(rod_voxels.size > 1000, "rod voxels are present")
d = np.array([[volume.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
ijk = np.stack([rod_voxels % dims[0], (rod_voxels // dims[0]) % dims[1], rod_voxels // (dims[0] * dims[1])], axis=1)
points = np.array(volume.GetOrigin()) + (ijk * np.array(volume.GetSpacing())) @ d.T
segments = []
for row in range(truth.GetNumberOfRows()):
    if truth.GetColumnByName("Kind").GetValue(row) == "Rod":
        a = np.array([truth.GetColumnByName(n).GetValue(row) for n in ("ScannerX", "ScannerY", "ScannerZ")])
        b = np.array([truth.GetColumnByName(n).GetValue(row) for n in ("ScannerEndX", "ScannerEndY", "ScannerEndZ")])
        segments.append((a, b))
checks.expect(len(segments) == 9, "the CT phantom has nine rods")


def distance_to_segments(p):
    best = np.inf
    for a, b in segments:
        s = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
        best = min(best, np.linalg.norm(p - (a + s * (b - a))))
    return best


worst = max(distance_to_segments(p) for p in points[:: max(1, len(points) // 2000)])
# Rod radius 1.5 mm; a voxel centre labelled rod lies inside it.
checks.expect(worst <= 1.5 + 1e-6, "rod voxels lie within the rods' radius of the truth segments (worst %.3f mm)" % worst)
Delete(phantom)

# Angiograms: the documented camera, and pellet centroids at their projections.
phantom = StereotacticPhantom(GenerateAngiograms=1, SliceDimensions=[32, 32], NumberOfSlices=4)
views = ["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"]
images = [servermanager.Fetch(phantom, idx=port) for port in range(1, 5)]
truth = servermanager.Fetch(phantom, idx=5)
pellets = pellets_from_truth(truth)
checks.expect(len(pellets) == 16, "sixteen pellets")

sid, sod, pixel, stereo = 1000.0, 750.0, 0.4, 7.0
worst_centroid = 0.0
for name, image in zip(views, images):
    checks.expect(image.GetFieldData().GetAbstractArray("ViewName").GetValue(0) == name,
                  "output port order is %s" % views)
    width, height, _ = image.GetDimensions()
    checks.expect((width, height) == (512, 512) and image.GetOrigin() == (0, 0, 0) and image.GetSpacing() == (1, 1, 1),
                  "%s: point coordinates are pixel (u, v)" % name)
    P = matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)

    # The camera as documented: PA source posterior (+y), LAT source at the patient's right (-x),
    # the pair turned by -/+ half the stereo angle about +z, rows running from superior to inferior.
    direction, eye = name.split("_")
    angle = math.radians((-0.5 if eye == "Left" else 0.5) * stereo)
    toward_source = np.array([0.0, 1.0, 0.0]) if direction == "PA" else np.array([-1.0, 0.0, 0.0])
    g = np.array([[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]])
    source = sod * (g @ toward_source)
    forward = -(g @ toward_source)
    down = np.array([0.0, 0.0, -1.0])
    right = np.cross(down, forward)
    K = np.array([[sid / pixel, 0, (width - 1) / 2], [0, sid / pixel, (height - 1) / 2], [0, 0, 1]])
    R = np.stack([right, down, forward])
    expected_P = K @ np.hstack([R, (-R @ source)[:, None]])
    checks.expect(np.abs(P - expected_P).max() < 1e-9 * np.abs(expected_P).max(), "%s: P is the documented camera" % name)

    errors = pellet_centroid_errors(image, pellets)
    visible = len(errors)
    for label, error in sorted(errors.items()):
        worst_centroid = max(worst_centroid, error)
        checks.expect(error < 0.05, "%s %s: centroid %.4f px from P X" % (name, label, error))
    checks.expect(visible == 8, "%s: the eight pellets of its view are in the image (%d)" % (name, visible))
print("worst pellet centroid error: %.4f px" % worst_centroid)

# Unsubtracted holds the pellets on top of the anatomy; Subtracted is the contrast only.
image = images[0]
unsub = vtk_to_numpy(image.GetPointData().GetArray("Unsubtracted"))
sub = vtk_to_numpy(image.GetPointData().GetArray("Subtracted"))
markers = vtk_to_numpy(image.GetPointData().GetArray("Markers"))
checks.expect(np.all(unsub + 1e-5 >= markers + sub), "Unsubtracted contains pellets and contrast")
checks.expect(0 < np.count_nonzero(sub) < sub.size / 2, "Subtracted shows the vessels only")

checks.finish()
