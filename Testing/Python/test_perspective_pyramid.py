"""Perspective Pyramid on the phantom, as a user runs it: the CT localised in the frame, warped into
the pyramid of a PA angiogram's camera. Every sample is the volume's trilinear value at the frame
point on its pixel's ray at its slice's depth (an independent numpy evaluation), the pyramid covers
the volume's depth range and only the pixels it projects to, the result is the same with 1 and 2
threads, and bad input is refused with a message."""
import numpy as np
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import camera_table, field_matrix, source_of

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                              DetectorSubsamples=1)
localized = FrameLocalization(Input=phantom)
volume_data = servermanager.Fetch(localized)
angiogram = OutputPort(phantom, 1)
P_true = field_matrix(servermanager.Fetch(phantom, idx=1).GetFieldData(), "ProjectionMatrix", 3, 4)

pyramid = PerspectivePyramid(Input=localized, Camera=angiogram)
out = servermanager.Fetch(pyramid)
fd = out.GetFieldData()
extent = out.GetExtent()
P = field_matrix(fd, "ProjectionMatrix", 3, 4)
depths = vtk_to_numpy(fd.GetArray("PyramidDepths"))
print("pyramid extent %s, %d slices, depth %.1f..%.1f mm, step %.3f mm"
      % (extent, len(depths), depths[0], depths[-1], fd.GetArray("PyramidSliceSpacing").GetValue(0)))
scaled = P_true / np.linalg.norm(P_true[:, :3][2])
checks.expect(np.allclose(P, scaled, rtol=1e-9, atol=1e-9) or np.allclose(P, -scaled, rtol=1e-9, atol=1e-9),
              "the output carries the camera (normalised)")
checks.expect(np.linalg.norm(P[2, :3]) > 0.999999, "the camera is normalised: depth = x2")
checks.expect(extent[4] == 0 and extent[5] == len(depths) - 1 and depths[0] > depths[-1],
              "k runs from far to near, one depth per slice")

# The volume's corners: the pyramid spans exactly their depths and stays inside the image.
dims = np.array(volume_data.GetDimensions())
origin, spacing = np.array(volume_data.GetOrigin()), np.array(volume_data.GetSpacing())
direction = np.array([[volume_data.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
corners = np.array([origin + direction @ (spacing * np.array([(dims[a] - 0.5) if (c >> a) & 1 else -0.5
                                                              for a in range(3)])) for c in range(8)])
h = np.c_[corners, np.ones(8)] @ P.T
checks.near(depths[0], h[:, 2].max(), 1e-6, "far depth = the farthest corner")
checks.near(depths[-1], h[:, 2].min(), 1e-6, "near depth = the nearest corner")
u, v = h[:, 0] / h[:, 2], h[:, 1] / h[:, 2]
# VolumeEdges "Outer Sample Centres": the volume ends at its outermost sample centres.
outer = servermanager.Fetch(PerspectivePyramid(Input=localized, Camera=angiogram, VolumeEdges="Outer Sample Centres"))
outer_depths = vtk_to_numpy(outer.GetFieldData().GetArray("PyramidDepths"))
centres = np.array([origin + direction @ (spacing * np.array([(dims[a] - 1) if (c >> a) & 1 else 0
                                                              for a in range(3)])) for c in range(8)])
hc = np.c_[centres, np.ones(8)] @ P.T
checks.near(outer_depths[0], hc[:, 2].max(), 1e-6, "outer sample centres: far depth = the farthest centre")
checks.near(outer_depths[-1], hc[:, 2].min(), 1e-6, "outer sample centres: near depth = the nearest centre")
checks.expect(extent[0] == max(0, int(np.floor(u.min()))) and extent[1] == min(511, int(np.ceil(u.max())))
              and extent[2] == max(0, int(np.floor(v.min()))) and extent[3] == min(511, int(np.ceil(v.max()))),
              "the pixel rectangle is the volume's projection inside the image: %s" % (extent[:4],))

# Samples against an independent trilinear evaluation at the frame point of each sample.
values = vtk_to_numpy(volume_data.GetPointData().GetScalars()).reshape(dims[::-1])
samples = vtk_to_numpy(out.GetPointData().GetScalars()).reshape(len(depths), extent[3] - extent[2] + 1,
                                                               extent[1] - extent[0] + 1)
Minv = np.linalg.inv(P[:, :3])
rng = np.random.default_rng(5)
errors, inside = [], 0
for trial in range(3000):
    i, j, k = rng.integers(extent[0], extent[1] + 1), rng.integers(extent[2], extent[3] + 1), rng.integers(len(depths))
    X = Minv @ (depths[k] * np.array([i, j, 1.0]) - P[:, 3])
    idx = np.linalg.solve(direction, X - origin) / spacing
    if (idx < 0).any() or (idx > dims - 1).any():
        continue
    inside += 1
    f = np.floor(idx).astype(int)
    f = np.minimum(f, dims - 2)
    t = idx - f
    value = 0.0
    for c in range(8):
        o = np.array([(c >> a) & 1 for a in range(3)])
        w = np.prod(np.where(o, t, 1 - t))
        value += w * values[f[2] + o[2], f[1] + o[1], f[0] + o[0]]
    errors.append(abs(value - samples[k, j - extent[2], i - extent[0]]))
errors = np.array(errors)
print("%d samples inside the volume: largest difference from numpy %.2e HU" % (inside, errors.max()))
checks.expect(inside > 1000, "enough samples fall inside the volume (%d)" % inside)
checks.expect(errors.max() < 2e-3, "every sample is the volume's trilinear value on its ray (%.2e HU)" % errors.max())

# One and two threads: the same samples, bit for bit.
results = []
for threads in (1, 2):
    vtkSMPTools.Initialize(threads)
    again = PerspectivePyramid(Input=localized, Camera=angiogram, Interpolation="Cubic B-Spline", SliceSpacing=3.0)
    results.append(vtk_to_numpy(servermanager.Fetch(again).GetPointData().GetScalars()).copy())
    Delete(again)
vtkSMPTools.Initialize(2)
checks.expect(np.array_equal(results[0], results[1]), "1 and 2 threads give the same pyramid")


# Bad input: a message that says what to fix, an empty output.
def table_camera(P, size=None):
    return source_of(camera_table(P, size))


def fails_with(what, words, **inputs):
    f = PerspectivePyramid(**inputs)
    text = captured_messages(lambda: f.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (what, words, text[-300:]))
    checks.expect(servermanager.Fetch(f).GetNumberOfPoints() == 0, "%s: the output is empty" % what)
    Delete(f)


import builtins
fails_with("no camera", ["connect the view's Angiogram Camera"], Input=localized)
fails_with("a camera without a matrix", ["ProjectionMatrix"], Input=localized, Camera=table_camera(None, [512, 512]))
fails_with("no image size", ["image size is unknown"], Input=localized, Camera=table_camera(P_true))
# The source inside the head: a camera 40 mm from the frame origin.
C = np.array([0.0, 40.0, 0.0])
R = np.array([[-1.0, 0, 0], [0, 0, -1], [0, -1, 0]])
K = np.array([[2500.0, 0, 255.5], [0, 2500, 255.5], [0, 0, 1]])
inside_camera = K @ np.c_[R, -R @ C]
fails_with("the source inside the volume", ["behind the X-ray source"], Input=localized,
           Camera=table_camera(inside_camera, [512, 512]))
# A camera looking elsewhere: the volume projects outside the image.
away = K @ np.c_[R, -R @ np.array([3000.0, 700.0, 0.0])]
fails_with("a volume outside the image", ["does not project into the 512 x 512 image"], Input=localized,
           Camera=table_camera(away, [512, 512]))
fails_with("a zero image size", ["image size"], Input=localized, Camera=angiogram, ImageSize=[0, -3])
nan_spacing = ProgrammableFilter(Input=localized, OutputDataSetType="vtkImageData",
                                 Script="out = self.GetOutput(); out.ShallowCopy(self.GetInput()); "
                                        "out.SetSpacing(1.0, float('nan'), 2.0)")
fails_with("NaN spacing", ["spacing"], Input=nan_spacing, Camera=angiogram)
# The volume as the kernel reads it (here its B-spline coefficients) is kept for the next view of
# the same volume, and made again when the volume changes: each view equals a fresh filter's.
import time  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData  # noqa: E402

mine = vtkImageData()
mine.DeepCopy(volume_data)
source = source_of(mine)
P_b = P_true.copy()
P_b[:, 3] += P_true[:, 0] * 3.0  # the camera moved: a new view
kept = PerspectivePyramid(Input=source, Camera=source_of(camera_table(P_true)), Interpolation="Cubic B-Spline")
kept.UpdatePipeline()


def same_as_fresh(P_view, what):
    table = camera_table(P_view)
    kept.Camera = source_of(table)
    start = time.perf_counter()
    kept.UpdatePipeline()
    seconds = time.perf_counter() - start
    fresh = PerspectivePyramid(Input=source, Camera=source_of(table), Interpolation="Cubic B-Spline")
    start = time.perf_counter()
    fresh.UpdatePipeline()
    fresh_seconds = time.perf_counter() - start
    a = vtk_to_numpy(servermanager.Fetch(kept).GetPointData().GetScalars())
    b = vtk_to_numpy(servermanager.Fetch(fresh).GetPointData().GetScalars())
    print("%s: %.3f s with the kept coefficients, %.3f s fresh" % (what, seconds, fresh_seconds))
    checks.expect(a.shape == b.shape and np.array_equal(a, b), "%s equals a fresh pyramid's" % what)
    Delete(fresh)
    return a


same_as_fresh(P_b, "a new view of the same volume")
values = vtk_to_numpy(mine.GetPointData().GetScalars())
values *= 0.5  # the volume's values change in place
mine.GetPointData().GetScalars().Modified()
changed = same_as_fresh(P_b, "the view after the volume changed")
checks.expect(np.abs(changed).max() > 0, "the changed volume is warped")
checks.finish()
