"""Rendering PSF: the thesis's chapter 5 experiments with our renderer, figure by figure, for the
default pyramid (linear, supersampled antialiasing), the Gaussian antialiasing, none, and the cubic
B-spline; widths in pixels, 3 dB points in cycles/pixel, how far each voxel's centroid lies from
P X (RMS and largest, px: what the width buys), and the time of each measurement. One voxel to one
pixel at 750 mm (the thesis's scale; it gives no perspective for these figures), 200 voxels, 32
random fields; the thesis gives no angles for Figs. 5.3-5.4: 30 degrees here.

Then the same single voxels through ParaView's own GPU volume mapper in VTK's additive blend (the
5.11 representation's menu does not list it; its value passes through), both PSFs binned and read
alike: ParaView has no PSF measurement of its own.

Run: pvpython Testing/Benchmarks/psf_benchmark.py   (or ./run bench)
"""
import os
import sys
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import black_view, image_from_array, source_of  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

parser = benchmark_parser("accepted for ./run bench; nothing here renders")
parser.add_argument("--voxels", type=int, default=200)
args = parse_and_load_plugin(parser, globals())


def summary(proxy):
    t = servermanager.Fetch(proxy, idx=5)
    names = [t.GetColumn(0).GetValue(i) for i in range(t.GetNumberOfRows())]
    return {n: (t.GetColumn(1).GetValue(i), t.GetColumn(2).GetValue(i)) for i, n in enumerate(names)}


SETTINGS = [("linear, supersampled antialiasing (default)", "Linear", "Supersampled"),
            ("linear, Gaussian antialiasing", "Linear", "Gaussian"), ("linear, no antialiasing", "Linear", "Off"),
            ("cubic B-spline, no antialiasing", "Cubic B-Spline", "Off")]
FIGURES = [("5.2 translation only", [0, 0, 0], "1.5 px"), ("5.3 turned about u (x), 30 deg", [30, 0, 0], "wider in v"),
           ("5.4 turned about v (y), 30 deg", [0, 30, 0], "wider in u"), ("5.5 turned about the ray (z), 3 deg", [0, 0, 3], "wider, symmetric"),
           ("5.7 turned about all three (20, 30, 40)", [20, 30, 40], "about 2 px")]
print("Rendering PSF, one voxel per pixel at 750 mm, %d voxels, 32 random fields" % args.voxels)
for label, kernel, aa in SETTINGS:
    print("\n%s" % label)
    print("%-42s %9s %9s %9s %9s %11s %11s %13s %8s   thesis" % ("figure", "FWHM u", "FWHM v", "FWTM u", "FWTM v",
                                                                 "3dB PSF u/v", "3dB fld u/v", "centroid rms/max",
                                                                 "time s"))
    for name, rotation, thesis in FIGURES:
        psf = RenderingPSF(Camera=None, Rotation=rotation, Interpolation=kernel, Antialiasing=aa,
                           NumberOfVoxels=args.voxels, SweepAxis="None")
        t = time.perf_counter()
        psf.UpdatePipeline()
        s = summary(psf)
        seconds = time.perf_counter() - t
        fwhm, fwtm = s["FWHM, direct (px)"], s["FWTM, direct (px)"]
        db, field = s["3 dB point, MTF of the PSF (cycles/px)"], s["3 dB point, MTF of random fields (cycles/px)"]
        rms, largest = s["centroid less P X, RMS (px)"], s["centroid less P X, largest (px)"]
        print("%-42s %9.2f %9.2f %9.2f %9.2f %5.2f/%5.2f %5.2f/%5.2f %6.3f/%6.3f %8.2f   %s"
              % (name, fwhm[0], fwhm[1], fwtm[0], fwtm[1], db[0], db[1], field[0], field[1],
                 np.hypot(rms[0], rms[1]), max(largest), seconds, thesis))
        Delete(psf)
    psf = RenderingPSF(Camera=None, Interpolation=kernel, Antialiasing=aa, NumberOfVoxels=8, NumberOfFields=0,
                       SweepAxis="v", SweepVoxels=64)
    t = time.perf_counter()
    psf.UpdatePipeline()
    seconds = time.perf_counter() - t
    w = servermanager.Fetch(psf, idx=4)
    g = np.array([w.GetColumnByName("FWHM u (Gaussian)").GetValue(i) for i in range(w.GetNumberOfRows())])
    d = np.array([w.GetColumnByName("FWHM u (direct)").GetValue(i) for i in range(w.GetNumberOfRows())])
    print("%-42s Gaussian FWHM %.2f at 0, %.2f at 45, %.2f at 90 (range %.2f-%.2f); direct %.2f-%.2f; %.1f s   "
          "1.0 -> 1.5 -> 1.0 px" % ("5.6 FWHM against a turn about v, 0-90", g[0], g[45], g[90], g.min(), g.max(),
                                    d.min(), d.max(), seconds))
    Delete(psf)


# ParaView's own renderer beside ours: its GPU mapper ("GPU Based", llvmpipe here) has an additive
# blend in VTK that the 5.11 representation's BlendMode menu does not list (Composite, Isosurface,
# Slice); its value, 4, is passed through. Under a constant opacity k the mapper sums k s along each
# ray (tested: halving the voxel halves the image), a line integral; its CPU mapper ("Ray Cast
# Only") does not (halving the voxel scales its additive image by 0.67), so it is left out. The
# image is read back in 8 bits. Both PSFs' profiles are made as the filter makes its own (the
# samples within 1/8 px of the line through P X, in 1/8 px bins) and read by the same function.
from vtkmodules.vtkCommonTransforms import vtkTransform  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

SIZE, DISTANCE, BINS, RADIUS = 64, 750.0, 4, 4


def grid_rotation(degrees):
    """Rz Ry Rx of the angles about the camera's u, v and viewing axes (here x, y, z)."""
    a, b, c = np.radians(degrees)
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return rz @ ry @ rx


def profiles_of_samples(offsets, values):
    """The PSF's profiles along u and along v as the filter makes its own (output 1): the samples
    within half a 2D bin (1 / (2 BINS) px) of the line through P X, binned along it at
    1 / (2 BINS) px over +-RADIUS px; a bin no sample fell in is left NaN."""
    fine, lines = 2 * BINS, []
    for axis in (0, 1):
        on, off = offsets[:, axis], offsets[:, 1 - axis]
        keep = np.abs(off) <= 0.5 / BINS
        b = np.rint(on[keep] * fine).astype(int) + RADIUS * fine
        n = 2 * RADIUS * fine + 1
        inside = (b >= 0) & (b < n)
        total = np.bincount(b[inside], values[keep][inside], n)
        count = np.bincount(b[inside], None, n)
        lines.append(np.where(count > 0, total / np.maximum(count, 1), np.nan))
    return lines


def fwhm_of_profile(line):
    """The full width at half maximum of a profile (px): empty bins between their neighbours, the
    linear crossings of half the peak on either side of it."""
    known = np.isfinite(line)
    line = np.interp(np.arange(len(line)), np.flatnonzero(known), line[known])
    half, top = 0.5 * line.max(), int(np.argmax(line))
    right = next(i for i in range(top, len(line)) if line[i] < half)
    left = next(i for i in range(top, -1, -1) if line[i] < half)
    r = right - 1 + (line[right - 1] - half) / (line[right - 1] - line[right])
    l_ = left + 1 - (line[left + 1] - half) / (line[left + 1] - line[left])
    return (r - l_) / (2 * BINS)


def paraview_gpu_psf(rotation, count, seed=1):
    """(FWHM u and v px, centroid RMS and largest px, seconds a voxel) of single voxels rendered
    additively by ParaView's GPU mapper, one voxel to a pixel at DISTANCE mm, the grid turned by
    `rotation`."""
    rng = np.random.default_rng(seed)
    R = grid_rotation(rotation)
    n = 9
    values = np.zeros(n ** 3, np.float32)
    values[(4 * n + 4) * n + 4] = 1.0
    image = image_from_array(values, name="voxel", dimensions=(n, n, n))
    source = source_of(image)
    view = black_view(SIZE)
    display = Show(source, view)
    display.SetRepresentationType("Volume")
    ColorBy(display, ("POINTS", "voxel"))
    display.VolumeRenderingMode = "GPU Based"
    GetColorTransferFunction("voxel").RGBPoints = [0.0, 1, 1, 1, 1.0, 1, 1, 1]
    GetOpacityTransferFunction("voxel").Points = [0.0, 1.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
    display.ScalarOpacityUnitDistance = 1.0
    display.BlendMode = 4  # VTK's additive blend
    transform = vtkTransform()
    transform.SetMatrix([*R[0], 0, *R[1], 0, *R[2], 0, 0, 0, 0, 1])
    display.Orientation = list(transform.GetOrientation())
    Render(view)
    camera = view.GetActiveCamera()
    camera.SetPosition(0.0, 0.0, -DISTANCE)
    camera.SetFocalPoint(0.0, 0.0, 0.0)
    camera.SetViewUp(0.0, -1.0, 0.0)
    camera.SetViewAngle(np.degrees(2.0 * np.arctan(0.5 * SIZE / DISTANCE)))
    view.CameraParallelProjection = 0
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ReadFrontBufferOff()
    grab.SetInputBufferTypeToRGB()
    offsets, samples, centroids = [], [], []
    v, u = np.mgrid[0:SIZE, 0:SIZE]
    start = time.perf_counter()
    for _ in range(count):
        centre = R @ rng.uniform(-0.5, 0.5, 3)
        image.SetOrigin(*(centre - 4.0))  # the middle voxel at the centre, turned about it
        image.Modified()
        source.GetClientSideObject().Modified()
        source.MarkModified(source)
        display.Origin = list(centre)
        camera.SetClippingRange(DISTANCE - 20.0, DISTANCE + 20.0)
        Render(view)
        grab.Modified()
        grab.Update()
        shot = grab.GetOutput()
        rgb = vtk_to_numpy(shot.GetPointData().GetScalars()).reshape(SIZE, SIZE, 3)[::-1, :, 0].astype(float)
        # Camera right is +x, image down +y: P X = (31.5, 31.5) + 750 (x, y) / (750 + z).
        at = 0.5 * (SIZE - 1) + DISTANCE * centre[:2] / (DISTANCE + centre[2])
        d = np.stack([u.ravel() - at[0], v.ravel() - at[1]], axis=1)
        near = (np.abs(d) <= RADIUS + 0.5).all(axis=1)
        offsets.append(d[near])
        samples.append(rgb.ravel()[near])
        w = rgb.ravel()[near]
        centroids.append((d[near] * w[:, None]).sum(axis=0) / w.sum())
    seconds = (time.perf_counter() - start) / count
    Delete(display)
    Delete(view)
    Delete(source)
    widths = [fwhm_of_profile(line) for line in profiles_of_samples(np.concatenate(offsets), np.concatenate(samples))]
    c = np.array(centroids)
    return widths, float(np.sqrt((c ** 2).sum(axis=1).mean())), np.abs(c).max(), seconds


def our_psf(rotation, count):
    """The same of our renderer: the filter's own profiles (output 1) read by fwhm_of_profile."""
    psf = RenderingPSF(Camera=None, Rotation=rotation, NumberOfVoxels=count, NumberOfFields=0, SweepAxis="None",
                       Oversampling=BINS, Radius=RADIUS)
    t = time.perf_counter()
    psf.UpdatePipeline()
    seconds = (time.perf_counter() - t) / count
    profiles = servermanager.Fetch(psf, idx=1)
    lines = [vtk_to_numpy(profiles.GetColumnByName(name)).astype(float) for name in ("Horizontal (u)", "Vertical (v)")]
    s = summary(psf)
    Delete(psf)
    return ([fwhm_of_profile(line) for line in lines], np.hypot(*s["centroid less P X, RMS (px)"]),
            max(s["centroid less P X, largest (px)"]), seconds)


print("\nBeside ParaView's GPU mapper (additive, 8-bit read-back), one voxel per pixel at 750 mm, %d voxels;"
      "\nFWHM u / v of profiles made and read alike for both, centroid less P X (px)" % args.voxels)
print("%-42s %15s %18s %12s %15s %18s %12s" % ("grid turn", "ours FWHM u/v", "centroid rms/max", "ms a voxel",
                                              "ParaView u/v", "centroid rms/max", "ms a voxel"))
for name, rotation, _ in FIGURES:
    a, o_rms, o_max, o_s = our_psf(rotation, args.voxels)
    b, p_rms, p_max, p_s = paraview_gpu_psf(rotation, args.voxels)
    print("%-42s %7.2f / %5.2f %8.3f / %6.3f %12.1f %7.2f / %5.2f %8.3f / %6.3f %12.1f"
          % (name, a[0], a[1], o_rms, o_max, 1e3 * o_s, b[0], b[1], p_rms, p_max, 1e3 * p_s))
