"""Where a new view's time goes: Perspective Pyramid + Over Projection on the real head CT (int16
as read from disk, as a user's volume arrives), a PA C-arm camera, 512 x 512 detector, stage by
stage from the filters' own timer-log events (ParaView's Tools > Timer Log shows the same), for
the first view, a new view of the same volume (the camera moved), a second new view to a pyramid
of another size, and a re-render (a transfer-function change). Beside it, VTK's own perspective
warp, vtkImageReslice with the projective transform of the same frustum (same pixels, near and far
depths and number of slices; its slices are evenly spaced in 1/z, ours in z), linear, in the same
run, for the warp's samples per second.

Run: pvpython Testing/Benchmarks/new_view_benchmark.py [--repeats N]   (or ./run bench)
"""
import os
import resource
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonMath import vtkMatrix4x4
from vtkmodules.vtkCommonSystem import vtkTimerLog
from vtkmodules.vtkCommonTransforms import vtkPerspectiveTransform
from vtkmodules.vtkImagingCore import vtkImageReslice

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, c_arm_camera, camera_table, centred_head_ct_image, field_matrix, source_of  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

parser = benchmark_parser("(accepted for ./run bench)")
parser.add_argument("--repeats", type=int, default=3)
args = parse_and_load_plugin(parser, globals())
SIZE = 512

image, hu, spacing = centred_head_ct_image(np.int16)
volume = source_of(image)
P, _, _, _ = c_arm_camera([0, 0, 0], [0, 1, 0], [0, 0, -1], 750.0, 1000.0 / 0.4, (SIZE, SIZE))
table = camera_table(P, (SIZE, SIZE))
camera = source_of(table)

ctf = GetColorTransferFunction("ImageScalars")
ctf.ApplyPreset("Black-Body Radiation", True)
ctf.RescaleTransferFunction(-1000.0, 2000.0)
otf = GetOpacityTransferFunction("ImageScalars")
POINTS = [-1000.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 1000.0, 0.05, 0.5, 0.0, 2000.0, 0.3, 0.5, 0.0]
otf.Points = POINTS


def stages(action):
    """(wall seconds, {event: seconds}, page faults) of action(), from the timer log's start and
    end events and the process's minor page faults (first touches of fresh memory)."""
    vtkTimerLog.ResetLog()
    vtkTimerLog.LoggingOn()
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    start = time.perf_counter()
    action()
    wall = time.perf_counter() - start
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults
    open_events, totals = {}, {}
    for i in range(vtkTimerLog.GetNumberOfEvents()):
        name, t, kind = vtkTimerLog.GetEventString(i), vtkTimerLog.GetEventWallTime(i), vtkTimerLog.GetEventType(i)
        if not (name.startswith("Perspective Pyramid:") or name.startswith("Over Projection:")):
            continue
        if kind == 1:  # START
            open_events[name] = t
        elif kind == 2 and name in open_events:  # END
            totals[name] = totals.get(name, 0.0) + t - open_events.pop(name)
    return wall, totals, faults


def move(dx):
    """A new view: the C-arm's source moved sideways by dx mm (the same pyramid size, nearly)."""
    moved = P.copy()
    moved[:, 3] += dx * P[:, 0] / 2500.0 * 750.0 / 1000.0
    table.GetColumnByName("ProjectionMatrix").SetTuple(0, list(moved.ravel()))
    table.Modified()


SETTINGS = [
    ("linear, no AA, 1 mm", dict(Interpolation="Linear", Antialiasing="Off", SliceSpacing=1.0), "Colour Opacity"),
    ("linear, Supersampled (default), 1 mm", dict(Interpolation="Linear", SliceSpacing=1.0), "Colour Opacity"),
    ("linear, no AA, 1 mm, step 3", dict(Interpolation="Linear", Antialiasing="Off", SliceSpacing=1.0, PixelStep=3),
     "Colour Opacity"),
    ("tricubic, no AA, 1 mm", dict(Interpolation="Cubic B-Spline", Antialiasing="Off", SliceSpacing=1.0),
     "Colour Opacity"),
    ("linear, no AA, 1 mm, Additive", dict(Interpolation="Linear", Antialiasing="Off", SliceSpacing=1.0), "Additive"),
]
NAMES = ["Perspective Pyramid: read the volume", "Perspective Pyramid: low-pass and prefilter",
         "Perspective Pyramid: resample the slices", "Over Projection: composite"]
SHORT = ["read", "prefilter", "resample", "composite"]

print("A new view, stage by stage: head CT %s int16 voxels, %d x %d detector, %d threads"
      % ("x".join(map(str, hu.shape[::-1])), SIZE, SIZE, os.cpu_count()))
print("%-40s %-10s %9s %9s %9s %9s %9s %12s %10s %8s" % ("setting", "view", "total", *SHORT, "samples", "M/s warp",
                                                         "faults"))
warp_rates = {}
for name, properties, mode in SETTINGS:
    move(0.0)
    pyramid = PerspectivePyramid(Input=volume, Camera=camera, **properties)
    rendering = OverProjection(Input=pyramid, Mode=mode, ColorTransferFunction=ctf, OpacityTransferFunction=otf,
                               AdditiveOffset=1000.0 if mode == "Additive" else 0.0)
    renderer = rendering.GetClientSideObject()
    rows = [("first", lambda: renderer.Update())]
    rows.append(("new", lambda: (move(3.0), renderer.Update())))
    # The second new view is the first whose buffer is reused: while the first one is made, Over
    # Projection still holds the first view's pyramid, so it gets a fresh buffer (its first touch).
    rows.append(("next new", lambda: (move(6.0), renderer.Update())))
    rows.append(("new size", lambda: (pyramid.SetPropertyWithName("SliceSpacing", properties["SliceSpacing"] * 0.99),
                                      pyramid.UpdateVTKObjects(), renderer.Update())))
    rows.append(("re-render", lambda: (otf.SetPropertyWithName("Points", POINTS[:5] + [0.005] + POINTS[6:]),
                                       otf.UpdateVTKObjects(), renderer.Update())))
    for view, action in rows:
        wall, totals, faults = stages(action)
        # (No Fetch here: a fetched copy would hold the pyramid's buffer, and the next view would
        # have to allocate and touch a fresh one.)
        samples = pyramid.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()
        resample = totals.get(NAMES[2], 0.0)
        rate = samples / resample / 1e6 if resample > 0 else float("nan")
        if view == "next new":
            warp_rates[name] = rate
        print("%-40s %-10s %6.0f ms %s %12d %10.0f %8d" % (name, view, wall * 1e3,
              " ".join("%6.0f ms" % (totals.get(n, 0.0) * 1e3) for n in NAMES), samples, rate, faults))
    otf.Points = POINTS
    Delete(rendering)
    Delete(pyramid)

# VTK's own perspective warp of the same frustum.
move(0.0)
pyramid = PerspectivePyramid(Input=volume, Camera=camera, Interpolation="Linear", Antialiasing="Off", SliceSpacing=1.0)
data = servermanager.Fetch(pyramid)
e = data.GetExtent()
Pn = field_matrix(data.GetFieldData(), "ProjectionMatrix", 3, 4)
depths = vtk_to_numpy(data.GetFieldData().GetArray("PyramidDepths"))
Minv = np.linalg.inv(Pn[:, :3])
far, near, n = depths[0], depths[-1], len(depths)
alpha, beta = (1.0 / near - 1.0 / far) / (n - 1), 1.0 / far
# X = (Minv [i, j, 1] - Minv p (alpha k + beta)) / (alpha k + beta): 1/z linear in k.
H = np.zeros((4, 4))
H[:3, 0], H[:3, 1] = Minv[:, 0], Minv[:, 1]
H[:3, 2] = -alpha * (Minv @ Pn[:, 3])
H[:3, 3] = Minv[:, 2] - beta * (Minv @ Pn[:, 3])
H[3, 2], H[3, 3] = alpha, beta
matrix = vtkMatrix4x4()
for r in range(4):
    for c in range(4):
        matrix.SetElement(r, c, H[r, c])
transform = vtkPerspectiveTransform()
transform.SetMatrix(matrix)
reslice = vtkImageReslice()
reslice.SetInputData(image)
reslice.SetResliceTransform(transform)
reslice.SetInterpolationModeToLinear()
reslice.SetOutputOrigin(0.0, 0.0, 0.0)
reslice.SetOutputSpacing(1.0, 1.0, 1.0)
reslice.SetOutputExtent(e[0], e[1], e[2], e[3], 0, n - 1)
reslice.SetOutputScalarType(10)  # float, as ours
reslice.Update()


def again():
    reslice.Modified()
    reslice.Update()


seconds, _ = best_of(again, args.repeats)
reslice.SetInterpolationModeToCubic()  # VTK's cubic is Catmull-Rom-like, on the samples themselves
cubic_seconds, _ = best_of(again, args.repeats)
count = (e[1] - e[0] + 1) * (e[3] - e[2] + 1) * n
print("\nThe warp alone, same frustum and sample count (%d samples):" % count)
for label, ours, theirs in (("linear", "linear, no AA, 1 mm", seconds),
                            ("cubic", "tricubic, no AA, 1 mm", cubic_seconds)):
    print("  vtkImageReslice, projective transform, %-7s   %6.0f ms  %6.0f M samples/s"
          % (label + ":", theirs * 1e3, count / theirs / 1e6))
    print("  Perspective Pyramid, %-8s (next new view):   %6.0f ms  %6.0f M samples/s  (%.1f times)"
          % (label, count / warp_rates[ours] / 1e3, warp_rates[ours], warp_rates[ours] * theirs / count * 1e6))
