"""Angiogram-matched rendering: Perspective Pyramid + Over Projection against ParaView's own volume
mappers ("Ray Cast Only" and "GPU Based") with the same transfer function and camera, on the real
head CT and the phantom CT, 512 x 512. Every image is compared with a reference: double precision,
exact perspective ray marching at 8 samples per voxel of the same transfer function (numpy, this
file). Prints time (best of N), the error against the reference, and the peak memory.

Run: scripts/with-xvfb pvpython Testing/Benchmarks/rendering_benchmark.py
     [--repeats N] [--reference-samples 8] [--reference-cache DIR] [--render]   (or ./run bench)
"""
import os
import resource
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, black_view, c_arm_camera, camera_table, head_ct, image_from_array, view_pixels  # noqa: E402
from af_measure import source_of as producer  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

parser = benchmark_parser("also time ParaView's mappers (needs a display)")
parser.add_argument("--repeats", type=int, default=3)
parser.add_argument("--reference-samples", type=int, default=8, help="reference samples per voxel along a ray")
parser.add_argument("--reference-cache", help="keep the references here and reuse them (they take minutes)")
args = parse_and_load_plugin(parser, globals())
SIZE = 512
UNIT = 1.0  # mm: the opacity unit distance, ours and ParaView's


def peak_rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def camera_towards(centre, towards_source, down, distance=750.0, sid=1000.0, pixel=0.4):
    """(P, K, R, C): a C-arm camera like the phantom's, the source `distance` mm from `centre`."""
    return c_arm_camera(centre, towards_source, down, distance, sid / pixel, (SIZE, SIZE))


def table_camera(P):
    return producer(camera_table(P, (SIZE, SIZE)))


def tables(ctf, otf, lo, hi, n):
    """Colour (n x 3) and opacity (n) tables of ParaView's functions over [lo, hi]."""
    s = np.linspace(lo, hi, n)
    c, o = ctf.GetClientSideObject(), otf.GetClientSideObject()
    colour = np.array([[0.0, 0.0, 0.0]] * n)
    for i, x in enumerate(s):
        rgb = [0.0, 0.0, 0.0]
        c.GetColor(x, rgb)
        colour[i] = rgb
    return s, colour, np.array([o.GetValue(x) for x in s])


def reference(values, spacing, origin, P, ctf, otf, lo, hi, samples_per_voxel):
    """RGB over black (premultiplied C), double precision ray marching, trilinear sampling."""
    s, colour, opacity = tables(ctf, otf, lo, hi, 65536)
    nz, ny, nx = values.shape
    data = values.astype(np.float64)
    M, p = P[:, :3], P[:, 3]
    Minv = np.linalg.inv(M)
    C = -Minv @ p
    vv, uu = np.mgrid[0:SIZE, 0:SIZE].astype(np.float64)
    d = np.einsum("ij,jkl->ikl", Minv, np.stack([uu, vv, np.ones_like(uu)]))  # per unit depth
    dlen = np.linalg.norm(d, axis=0)
    corners = np.array([[origin[a] + (c >> a & 1) * (values.shape[2 - a] - 1) * spacing[a] for a in range(3)]
                        for c in range(8)])
    depths = corners @ M[2] + p[2]
    ds = min(spacing) / samples_per_voxel
    dz = ds / dlen.max()
    out, T = np.zeros((SIZE, SIZE, 3)), np.ones((SIZE, SIZE))
    z = depths.min()
    while z <= depths.max():
        X = C[:, None, None] + z * d
        idx = [(X[a] - origin[a]) / spacing[a] for a in range(3)]
        inside = ((idx[0] >= 0) & (idx[0] <= nx - 1) & (idx[1] >= 0) & (idx[1] <= ny - 1)
                  & (idx[2] >= 0) & (idx[2] <= nz - 1))
        if inside.any():
            i0 = [np.clip(np.floor(idx[a]).astype(int), 0, n - 2) for a, n in zip(range(3), (nx, ny, nz))]
            t = [idx[a] - i0[a] for a in range(3)]
            value = np.zeros_like(z * dlen)
            for corner in range(8):
                o = [(corner >> a) & 1 for a in range(3)]
                w = np.ones_like(value)
                for a in range(3):
                    w *= t[a] if o[a] else 1.0 - t[a]
                value += w * data[i0[2] + o[2], i0[1] + o[1], i0[0] + o[0]]
            k = np.clip((value - lo) / (hi - lo) * (len(s) - 1), 0, len(s) - 1)
            alpha = np.interp(k, np.arange(len(s)), opacity)
            a = np.where(inside, 1.0 - (1.0 - alpha) ** (dz * dlen / UNIT), 0.0)
            for c in range(3):
                out[..., c] += T * a * np.interp(k, np.arange(len(s)), colour[:, c])
            T *= 1.0 - a
        z += dz
    return out


def cached_reference(name, *arguments):
    """reference(*arguments), kept in --reference-cache when one is given."""
    if not args.reference_cache:
        return reference(*arguments)
    os.makedirs(args.reference_cache, exist_ok=True)
    path = os.path.join(args.reference_cache, "%s-%d-%d.npy" % (name, SIZE, args.reference_samples))
    if not os.path.exists(path):
        np.save(path, reference(*arguments))
    return np.load(path)


# (interpolation, slice spacing mm, pixel step, antialiasing, pre-integrated)
SS, GAUSS, OFF = "Supersampled", "Gaussian", "Off"
SETTINGS = [("Linear", 0.5, 1, SS, 0), ("Linear", 1.0, 1, SS, 0), ("Linear", 2.0, 1, SS, 0),
            ("Linear", 1.0, 2, SS, 0), ("Linear", 1.0, 2, GAUSS, 0), ("Linear", 1.0, 2, SS, 1),
            ("Linear", 1.0, 3, OFF, 0), ("Linear", 1.5, 3, OFF, 0), ("Linear", 2.0, 3, OFF, 1),
            ("Cubic B-Spline", 1.0, 1, SS, 0), ("Cubic B-Spline", 1.0, 2, SS, 0)]


def setting_name(interpolation, spacing_mm, step, antialiasing, preintegrated):
    aa = {SS: "", GAUSS: ", Gaussian AA", OFF: ", no AA"}[antialiasing]
    return "%s %.1f mm, step %d%s%s" % ("cubic" if interpolation.startswith("Cubic") else "linear", spacing_mm, step,
                                        aa, ", pre-int." if preintegrated else "")


def our_rendering(volume_source, P, ctf, otf, interpolation, spacing_mm, step=1, antialiasing=SS, preintegrated=0):
    """(new view s, re-render s, RGB over black on the 512 x 512 grid, pyramid samples)."""
    # The reference and ParaView's mappers end the volume at its outer sample centres: so do we here.
    pyramid = PerspectivePyramid(Input=volume_source, Camera=table_camera(P), Interpolation=interpolation,
                                 SliceSpacing=spacing_mm, PixelStep=step, Antialiasing=antialiasing,
                                 VolumeEdges="Outer Sample Centres")
    rendering = OverProjection(Input=pyramid, Mode="Colour Opacity", ColorTransferFunction=ctf,
                               OpacityTransferFunction=otf, TableSize=4096, ScalarOpacityUnitDistance=UNIT,
                               Preintegrated=preintegrated)
    rendering.UpdatePipeline()
    warp_algorithm, render_algorithm = pyramid.GetClientSideObject(), rendering.GetClientSideObject()

    def new_view():
        warp_algorithm.Modified()
        render_algorithm.Update()

    def re_render():
        render_algorithm.Modified()
        render_algorithm.Update()
    view_s, _ = best_of(new_view, args.repeats)
    render_s, _ = best_of(re_render, args.repeats)
    image = servermanager.Fetch(rendering)
    e = image.GetExtent()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("Rendering")).reshape(e[3] - e[2] + 1, e[1] - e[0] + 1, 4)
    full = np.zeros((SIZE, SIZE, 3))
    u1, v1 = min(e[1], SIZE - 1), min(e[3], SIZE - 1)  # a stepped rendering may reach past the edge
    full[e[2]:v1 + 1, e[0]:u1 + 1] = rgba[:v1 - e[2] + 1, :u1 - e[0] + 1, :3]
    samples = servermanager.Fetch(pyramid).GetNumberOfPoints()
    Delete(rendering)
    Delete(pyramid)
    return view_s, render_s, full, samples


def paraview_rendering(volume_source, K, R, C, ctf, otf, mode, lo, hi, points):
    """(s per frame, RGB over black) of ParaView's volume mapper in the same camera."""
    view = black_view(SIZE)
    display = Show(volume_source, view)
    display.SetRepresentationType("Volume")
    ColorBy(display, ("POINTS", "ImageScalars"))
    display.LookupTable = ctf
    display.ScalarOpacityFunction = otf
    display.ScalarOpacityUnitDistance = UNIT
    display.VolumeRenderingMode = mode
    display.Shade = 0
    # Showing the volume rescales the functions to the data range: put ours back.
    ctf.RescaleTransferFunction(lo, hi)
    otf.Points = points
    Render(view)  # the first render resets the camera; set ours after it
    camera = view.GetActiveCamera()
    camera.SetPosition(*C)
    camera.SetFocalPoint(*(C + 750.0 * R[2]))
    camera.SetViewUp(*(-R[1]))
    camera.SetViewAngle(np.degrees(2.0 * np.arctan(0.5 * SIZE / K[1, 1])))
    camera.SetWindowCenter(-(K[0, 2] - 0.5 * (SIZE - 1)) / (0.5 * SIZE), (K[1, 2] - 0.5 * (SIZE - 1)) / (0.5 * SIZE))
    view.CameraParallelProjection = 0
    camera.SetClippingRange(1.0, 3000.0)
    view.GetRenderer().ResetCameraClippingRange()
    Render(view)
    frames = []
    for _ in range(max(args.repeats, 3)):
        t = time.perf_counter()
        view.StillRender()
        frames.append(time.perf_counter() - t)
    rgb = view_pixels(view)[::-1, :, :3] / 255.0
    Delete(display)
    Delete(view)
    return min(frames), rgb


def error(image, ref):
    d = np.abs(image - ref).max(axis=2)
    return np.sqrt((d ** 2).mean()), np.percentile(d, 99)


def run_case(name, values, spacing, origin, P, K, R, C, lo, hi):
    volume_source = producer(image_from_array(values, spacing, origin, dtype=np.float32))
    ctf = GetColorTransferFunction("ImageScalars")
    ctf.ApplyPreset("Black-Body Radiation", True)
    ctf.RescaleTransferFunction(lo, hi)
    otf = GetOpacityTransferFunction("ImageScalars")
    points = [lo, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 1000.0, 0.05, 0.5, 0.0, hi, 0.3, 0.5, 0.0]
    otf.Points = points
    t = time.perf_counter()
    ref = cached_reference(name.split()[0].lower(), values, spacing, origin, P, ctf, otf, lo, hi,
                           args.reference_samples)
    print("\n%s: %s voxels of %s mm; reference (%d samples per voxel, double) in %.0f s"
          % (name, "x".join(map(str, values.shape[::-1])), "x".join("%.3g" % s for s in spacing),
             args.reference_samples, time.perf_counter() - t))
    print("%-44s %10s %10s %12s %10s %10s %9s" % ("method", "new view", "re-render", "samples", "RMS err",
                                                   "p99 err", "peak MB"))
    for setting in SETTINGS:
        view_s, render_s, image, samples = our_rendering(volume_source, P, ctf, otf, *setting)
        rms, p99 = error(image, ref)
        print("%-44s %8.0f ms %8.0f ms %12d %10.4f %10.4f %9.0f"
              % ("ours " + setting_name(*setting), view_s * 1e3, render_s * 1e3, samples, rms, p99, peak_rss_mb()))
    if args.render:
        for mode in ("Ray Cast Only", "GPU Based"):
            seconds, image = paraview_rendering(volume_source, K, R, C, ctf, otf, mode, lo, hi, points)
            rms, p99 = error(image, ref)
            print("%-44s %8.0f ms %11s %12s %10.4f %10.4f %9.0f"
                  % ("ParaView %s" % mode, seconds * 1e3, "(per frame)", "", rms, p99, peak_rss_mb()))
    Delete(volume_source)


print("Angiogram-matched rendering, %d threads, %d x %d image" % (os.cpu_count(), SIZE, SIZE))
vtkSMPTools.Initialize(os.cpu_count())

# The real head CT, centred on its own origin, seen from posterior (PA) like the phantom's PA view.
hu, spacing = head_ct()
origin = [-(hu.shape[2 - a] - 1) * spacing[a] / 2.0 for a in range(3)]
P, K, R, C = camera_towards([0, 0, 0], [0, 1, 0], [0, 0, -1])
run_case("Real head CT (InVesalius Cranium)", hu, spacing, origin, P, K, R, C, -1000.0, 2000.0)

# The phantom CT in its own scanner geometry (an untilted scan, identity direction).
phantom = StereotacticPhantom(Modality="CT", GenerateAngiograms=0)
image = servermanager.Fetch(phantom)
dims = image.GetDimensions()
values = vtk_to_numpy(image.GetPointData().GetArray("Intensity")).reshape(dims[2], dims[1], dims[0])
run_case("Phantom CT", values, image.GetSpacing(), image.GetOrigin(), P, K, R, C, -1000.0, 2000.0)
print("\npeak memory of the whole run: %.0f MB" % peak_rss_mb())
