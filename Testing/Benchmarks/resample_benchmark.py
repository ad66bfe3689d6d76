"""Speed and accuracy of Isotropic Resample, Gantry Tilt Correction and Resample With Transform on
the real head CT, beside
VTK's vtkImageReslice (as bundled with ParaView) on the same grids in the same run (pvpython).

    pvpython Testing/Benchmarks/resample_benchmark.py --plugin build/lib/.../AngioFusion.so

Time: the InVesalius head CT (256 x 256 x 108, 0.957 x 0.957 x 1.5 mm), best of --repeats runs.
Error: a band-limited analytic field sampled on exactly the same grid (the CT has no ground truth),
max and RMS |resampled - analytic| away from the borders, the field's amplitude being 1.
"""
import math
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkCommonMath import vtkMatrix4x4
from vtkmodules.vtkImagingCore import vtkImageBSplineCoefficients, vtkImageBSplineInterpolator, vtkImageReslice

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, head_ct, image_from_array, rotation_xyz, volume_array  # noqa: E402
from af_measure import sample_positions as points_of  # noqa: E402

from paraview.simple import *

KERNELS = ["Nearest", "Linear", "Cubic B-Spline", "Catmull-Rom", "Windowed Sinc"]
TRANSFORM_KERNELS = ["Nearest", "Linear", "Cubic B-Spline", "Catmull-Rom"]
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def image(values, spacing, direction=None):
    return image_from_array(values, spacing, direction=direction, name="Intensity")


def field(p):
    # 0.06, 0.05, 0.08 cycles/mm: below 0.13 cycles per 1.5 mm sample.
    return np.cos(2 * math.pi * 0.06 * p[..., 0] + 0.3) * np.cos(2 * math.pi * 0.05 * p[..., 1]) \
        * np.cos(2 * math.pi * 0.08 * p[..., 2] + 1.1)


def error(img, margin):
    values = volume_array(img)
    e = np.abs(values - field(points_of(img)))[margin:-margin, margin:-margin, margin:-margin]
    return e.max(), math.sqrt((e ** 2).mean())


def timed_copy(first, last, repeats):
    """(best wall time over `repeats` runs of `first` marked modified and `last` updated, a copy of
    last's output image)."""
    def once():
        first.Modified()
        last.Update()
        return last.GetOutputDataObject(0)
    seconds, out = best_of(once, repeats)
    copy = vtkImageData()
    copy.DeepCopy(out)
    return seconds, copy


def run_filter(proxy_factory, source_image, repeats, **props):
    producer = TrivialProducer()
    producer.GetClientSideObject().SetOutput(source_image)
    f = proxy_factory(Input=producer, **props)

    algorithm = f.GetClientSideObject()
    seconds, copy = timed_copy(algorithm, algorithm, repeats)
    Delete(f)
    Delete(producer)
    return seconds, copy


def reslice(source_image, reference, mode, repeats, axes=None):
    r = vtkImageReslice()
    r.SetInputData(source_image)
    r.SetOutputSpacing(reference.GetSpacing())
    r.SetOutputOrigin(reference.GetOrigin())
    r.SetOutputExtent(reference.GetExtent())
    if axes is not None:
        r.SetResliceAxes(axes)
    r.SetInterpolationMode(mode)
    r.SetBackgroundLevel(-1024)
    return timed_copy(r, r, repeats)


def mapped_error(img, moving_from_fixed, margin):
    """Max and RMS |resampled - field(MovingFromFixed x)| where x maps at least `margin` voxels
    inside the (same, axis-aligned) grid."""
    w, h, s = img.GetDimensions()
    values = volume_array(img)
    mapped = points_of(img) @ moving_from_fixed[:3, :3].T + moving_from_fixed[:3, 3]
    index = (mapped - np.array(img.GetOrigin())) / np.array(img.GetSpacing())
    keep = np.all((index >= margin) & (index <= np.array([w, h, s]) - 1 - margin), axis=-1)
    e = np.abs(values - field(mapped))[keep]
    return e.max(), math.sqrt((e ** 2).mean())


def bspline_reslice(source_image, axes, repeats):
    """VTK's own tricubic B-spline: vtkImageBSplineCoefficients, then vtkImageReslice with a
    vtkImageBSplineInterpolator, on the input's own grid."""
    coefficients = vtkImageBSplineCoefficients()
    coefficients.SetInputData(source_image)
    interpolator = vtkImageBSplineInterpolator()
    r = vtkImageReslice()
    r.SetInputConnection(coefficients.GetOutputPort())
    r.SetOutputSpacing(source_image.GetSpacing())
    r.SetOutputOrigin(source_image.GetOrigin())
    r.SetOutputExtent(source_image.GetExtent())
    r.SetResliceAxes(axes)
    r.SetInterpolator(interpolator)
    r.SetBackgroundLevel(-1024)
    return timed_copy(coefficients, r, repeats)


def table(title, rows):
    print("\n" + title)
    print("%-34s %10s %12s %12s" % ("method", "time (ms)", "max error", "rms error"))
    for name, seconds, (mx, rms) in rows:
        print("%-34s %10.0f %12.5f %12.5f" % (name, 1000 * seconds, mx, rms))


def main():
    parser = benchmark_parser("ignored (no rendering here)", plugin_required=True)
    parser.add_argument("--repeats", type=int, default=3)
    args = parse_and_load_plugin(parser, globals())
    print("threads: %d (%s backend)" % (vtkSMPTools.GetEstimatedNumberOfThreads(), vtkSMPTools.GetBackend()))
    hu, spacing = head_ct()
    shape = hu.shape

    # Isotropic resampling to 0.957 mm cubic voxels.
    ct = image(hu, spacing)
    analytic = image(field(points_of(image(np.zeros(shape, np.float32), spacing))).astype(np.float32), spacing)
    rows = []
    for kernel in KERNELS:
        seconds, _ = run_filter(IsotropicResample, ct, args.repeats, Interpolation=kernel)
        _, out = run_filter(IsotropicResample, analytic, 1, Interpolation=kernel)
        rows.append(("AngioFusion " + kernel, seconds, error(out, 6)))
    reference = out
    for mode, name in ((1, "vtkImageReslice linear"), (2, "vtkImageReslice cubic")):
        seconds, _ = reslice(ct, reference, mode, args.repeats)
        _, out = reslice(analytic, reference, mode, 1)
        rows.append((name, seconds, error(out, 6)))
    w, h, s = reference.GetDimensions()
    table("Isotropic resampling of the head CT to 0.957 mm cubic voxels (%d x %d x %d -> %d x %d x %d)"
          % (shape[2], shape[1], shape[0], w, h, s), rows)

    # Gantry-tilt correction of the same CT taken as tilted by 20 degrees about its rows.
    tilt = math.radians(20.0)
    # Rows tilted, the step along the table: columns i, (0, cos, sin), (0, 0, 1).
    direction = np.array([[1, 0, 0], [0, math.cos(tilt), 0], [0, math.sin(tilt), 1]])
    ct_tilted = image(hu, spacing, direction)
    analytic_tilted = image(field(points_of(image(np.zeros(shape, np.float32), spacing, direction))).astype(np.float32),
                            spacing, direction)
    rows = []
    for kernel in KERNELS:
        seconds, _ = run_filter(GantryTiltCorrection, ct_tilted, args.repeats, Interpolation=kernel,
                                OutputExtent="Crop To Data")
        _, out = run_filter(GantryTiltCorrection, analytic_tilted, 1, Interpolation=kernel,
                            OutputExtent="Crop To Data")
        rows.append(("AngioFusion " + kernel, seconds, error(out, 8)))
    reference = out
    # vtkImageReslice (VTK 9.1) ignores the input's direction: it works in "data" coordinates
    # y = origin + index * spacing, where world = origin + D (y - origin). The output grid
    # world = O' + R (index' h) is reached by the reslice axes [D^-1 R | origin + D^-1 (O' - origin)]
    # with the output origin at 0.
    ref_d = np.array([[reference.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    inverse = np.linalg.inv(direction)
    axes = vtkMatrix4x4()
    rotation = inverse @ ref_d
    translation = inverse @ np.array(reference.GetOrigin())  # input origin is 0 here
    for r_ in range(3):
        for c in range(3):
            axes.SetElement(r_, c, rotation[r_, c])
        axes.SetElement(r_, 3, translation[r_])
    ref_local = vtkImageData()
    ref_local.CopyStructure(reference)
    ref_local.SetOrigin(0.0, 0.0, 0.0)
    plain = image(hu, spacing)
    plain_analytic = image(vtk_to_numpy(analytic_tilted.GetPointData().GetScalars()).reshape(shape), spacing)
    for mode, name in ((1, "vtkImageReslice linear"), (2, "vtkImageReslice cubic")):
        seconds, _ = reslice(plain, ref_local, mode, args.repeats, axes)
        _, out = reslice(plain_analytic, ref_local, mode, 1, axes)
        out.SetOrigin(reference.GetOrigin())
        out.SetDirectionMatrix(*ref_d.ravel())
        rows.append((name, seconds, error(out, 8)))
    table("Gantry-tilt correction of the head CT taken as tilted 20 degrees (Crop To Data)", rows)

    # Resample With Transform: the CT turned by (5, -8, 12) degrees about its centre and shifted,
    # back onto its own grid (a registration overlay); vtkImageReslice takes MovingFromFixed as
    # its reslice axes (the CT's direction is the identity).
    centre = np.array(spacing) * (np.array(shape[::-1]) - 1) / 2
    turn = rotation_xyz(5.0, -8.0, 12.0)
    fixed_from_moving = np.eye(4)
    fixed_from_moving[:3, :3] = turn
    fixed_from_moving[:3, 3] = centre - turn @ centre + np.array([4.2, -3.1, 2.7])
    moving_from_fixed = np.linalg.inv(fixed_from_moving)
    rows = []
    for kernel in TRANSFORM_KERNELS:
        seconds, _ = run_filter(ResampleWithTransform, ct, args.repeats, Kernel=kernel,
                                Matrix=list(fixed_from_moving.ravel()))
        _, out = run_filter(ResampleWithTransform, analytic, 1, Kernel=kernel,
                            Matrix=list(fixed_from_moving.ravel()))
        rows.append(("AngioFusion " + kernel, seconds, mapped_error(out, moving_from_fixed, 6)))
    axes = vtkMatrix4x4()
    for r_ in range(4):
        for c in range(4):
            axes.SetElement(r_, c, moving_from_fixed[r_, c])
    for mode, name in ((0, "vtkImageReslice nearest"), (1, "vtkImageReslice linear"), (2, "vtkImageReslice cubic")):
        seconds, _ = reslice(ct, ct, mode, args.repeats, axes)
        _, out = reslice(analytic, ct, mode, 1, axes)
        rows.append((name, seconds, mapped_error(out, moving_from_fixed, 6)))
    seconds, _ = bspline_reslice(ct, axes, args.repeats)
    _, out = bspline_reslice(analytic, axes, 1)
    rows.append(("vtkImageBSpline* + vtkImageReslice", seconds, mapped_error(out, moving_from_fixed, 6)))
    table("Resample With Transform: the head CT turned by (5, -8, 12) degrees and shifted 5.9 mm, "
          "onto its own grid (%d x %d x %d)" % (shape[2], shape[1], shape[0]), rows)


if __name__ == "__main__":
    main()
