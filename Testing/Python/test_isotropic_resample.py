"""Isotropic Resample reproduces a band-limited analytic function within a stated error per kernel,
keeps the volume's centre, direction and extent, low-passes downsampled axes, and refuses sheared
or nonsensical input with a message."""
import math

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import image_from_array, source_of  # noqa: E402

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

# A rotated grid far from the origin, 0.9 x 0.9 x 3 mm voxels.
angle = math.radians(20)
D = np.array([[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]])
origin = np.array([1000.0, -500.0, 250.0])
spacing = np.array([0.9, 0.9, 3.0])
dims = (60, 50, 24)
frequencies = np.array([0.05, 0.03, 0.035])  # cycles/mm: at most 0.105 cycles per input sample


def field(points):
    local = (points - origin) @ D  # coordinates along the grid axes, mm
    return np.cos(2 * math.pi * frequencies[0] * local[..., 0] + 0.4) * np.cos(2 * math.pi * frequencies[1] * local[..., 1]) \
        * np.cos(2 * math.pi * frequencies[2] * local[..., 2] - 0.7)


def make_image(dims, origin, spacing, direction, values):
    return source_of(image_from_array(values, spacing, origin, direction, "Intensity", np.float32, dims))


k, j, i = np.mgrid[0:dims[2], 0:dims[1], 0:dims[0]]
points = origin + np.stack([i, j, k], axis=-1) * spacing @ D.T
source = make_image(dims, origin, spacing, D, field(points))

# Measured errors rounded up (see Documentation/IsotropicResample.md).
bounds = {"Nearest": 0.35, "Linear": 0.06, "Cubic B-Spline": 0.002, "Catmull-Rom": 0.007, "Windowed Sinc": 0.007}
for kernel, bound in bounds.items():
    resample = IsotropicResample(Input=source, Interpolation=kernel, VoxelSize=0.9)
    out = servermanager.Fetch(resample)
    od = np.array([[out.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    ow, oh, os_ = out.GetDimensions()
    checks.expect(out.GetSpacing() == (0.9, 0.9, 0.9), "%s: cubic voxels" % kernel)
    checks.expect(np.abs(od - D).max() < 1e-12, "%s: direction kept" % kernel)
    centre_in = origin + D @ (spacing * (np.array(dims) - 1) / 2)
    centre_out = np.array(out.GetOrigin()) + od @ (0.9 * (np.array([ow, oh, os_]) - 1) / 2)
    checks.expect(np.linalg.norm(centre_out - centre_in) < 1e-9, "%s: centre kept" % kernel)
    checks.expect((ow, oh, os_) == (60, 50, 80), "%s: extent kept: %s" % (kernel, (ow, oh, os_)))
    values = vtk_to_numpy(out.GetPointData().GetScalars()).reshape(os_, oh, ow)
    kk, jj, ii = np.mgrid[0:os_, 0:oh, 0:ow]
    opoints = np.array(out.GetOrigin()) + np.stack([ii, jj, kk], axis=-1) * 0.9 @ od.T
    error = np.abs(values - field(opoints))[12:-12, 6:-6, 6:-6]  # away from the mirrored borders
    print("%-16s max error %.5f, rms %.5f" % (kernel, error.max(), math.sqrt((error ** 2).mean())))
    checks.expect(error.max() < bound, "%s: max error %.5f < %g" % (kernel, error.max(), bound))
    Delete(resample)

# Downsampling a frequency above the new Nyquist: anti-aliasing removes most of it.
fine = np.cos(2 * math.pi * 0.4 * i)  # 0.4 cycles per sample along x
noisy = make_image(dims, origin, (1.0, 1.0, 1.0), np.eye(3), fine)
amplitudes = {}
for aa in (1, 0):
    r = IsotropicResample(Input=noisy, VoxelSize=2.0, Interpolation="Linear", AntiAlias=aa)
    v = vtk_to_numpy(servermanager.Fetch(r).GetPointData().GetScalars())
    amplitudes[aa] = np.abs(v).max()
    print("anti-alias %d: aliased amplitude %.3f" % (aa, amplitudes[aa]))
    Delete(r)
checks.expect(amplitudes[1] < 0.15 and amplitudes[1] < amplitudes[0] / 2,
              "anti-aliasing cuts the alias (%.3f, %.3f without)" % (amplitudes[1], amplitudes[0]))

# Bad input, for both resampling filters where it applies.
sheared = make_image(dims, origin, spacing, np.array([[1, 0, 0], [0, 1, 0.3], [0, 0, 0.954]]), field(points))
nan_spacing = make_image(dims, origin, (0.9, float("nan"), 3.0), D, field(points))
zero_spacing = make_image(dims, origin, (0.9, 0.9, 0.0), D, field(points))
for make, src, props, expected in ((IsotropicResample, sheared, {}, "Gantry Tilt Correction first"),
                                   (IsotropicResample, source, {"VoxelSize": -1.0}, "VoxelSize"),
                                   (IsotropicResample, source, {"VoxelSize": 0.001}, "2^31"),
                                   (IsotropicResample, nan_spacing, {}, "spacing along axis 1"),
                                   (GantryTiltCorrection, nan_spacing, {}, "spacing along axis 1"),
                                   (GantryTiltCorrection, zero_spacing, {}, "spacing along axis 2")):
    def run():
        f = make(Input=src, **props)
        f.UpdatePipeline()
    text = captured_messages(run)
    checks.expect(expected in text, "%s: the error names %r; got %r" % (props or "sheared", expected, text[:200]))

checks.finish()
