"""A radiograph's new view: Perspective Pyramid + Over Projection "Additive" against plastimatch's
DRR (`plastimatch drr`, its exact Siddon and its uniform algorithms, Debian's plastimatch 1.9.4)
on the real head CT, 512 x 512 detector, the same camera (plastimatch's own projection matrix,
read from the geometry file it writes, is the one both use), in the same run. Both integrate the
same field, HU + 1000 (mm), over the volume. Every image is compared with a reference computed
here in double precision: the exact integral of the trilinear field (clamped beyond the outer
voxel centres, to the voxels' outer faces) along each ray, by the midpoint rule at 1/16 of the
smallest voxel spacing, at every 4th pixel in u and v (128 x 128 rays, odd pixels: between those
a pixel step of 2 samples). Prints the time of a new
view (ours: the camera changed, best of N; plastimatch: its own "Total time", volume reading
excluded) and the relative RMS error (RMS of the difference over RMS of the reference).

Run: pvpython Testing/Benchmarks/drr_benchmark.py [--repeats N] [--reference-cache DIR]
     (or ./run bench; plastimatch comes with scripts/install-deps.sh --bench)
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, camera_table, head_ct, image_from_array, source_of  # noqa: E402

from paraview.simple import *  # noqa: E402

parser = benchmark_parser("(accepted for ./run bench)")
parser.add_argument("--repeats", type=int, default=3)
parser.add_argument("--reference-cache", help="keep the reference here and reuse it (it takes a minute)")
args = parse_and_load_plugin(parser, globals())
SIZE, PIXEL, SAD, SID = 512, 0.4, 750.0, 1000.0
STRIDE, OFFSET = 4, 1  # the reference's pixels: every 4th in u and v from 1 (odd: between a step 2's)

hu, spacing = head_ct()
field = (hu.astype(np.float32) + 1000.0)  # (z, y, x)
dims = np.array(field.shape[::-1])  # x, y, z
spacing = np.asarray(spacing, float)
origin = -(dims - 1) * spacing / 2.0  # centred on the isocentre


def run_plastimatch(algorithm, work):
    """(seconds plastimatch reports, image (rows v, columns u), P) of one DRR."""
    prefix = os.path.join(work, algorithm)
    command = ["plastimatch", "drr", "-i", algorithm, "-P", "none", "--sad", str(SAD), "--sid", str(SID),
               "-r", "%d %d" % (SIZE, SIZE), "-z", "%g %g" % (SIZE * PIXEL, SIZE * PIXEL),
               "-c", "%g %g" % ((SIZE - 1) / 2.0, (SIZE - 1) / 2.0), "-o", "0 0 0", "-n", "0 1 0",
               "--vup", "0 0 1", "-O", prefix, "-t", "raw", os.path.join(work, "ct.mha")]
    env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count()))
    run = subprocess.run(command, capture_output=True, text=True, env=env, check=True)
    seconds = float(re.search(r"Total time: ([0-9.eE+-]+)", run.stdout + run.stderr).group(1))
    image = np.fromfile(prefix + "0000.raw", dtype=np.float32).reshape(SIZE, SIZE).astype(float)
    numbers = [float(x) for x in open(prefix + "0000.txt").read().split()[:14]]
    centre, m = np.array(numbers[:2]), np.array(numbers[2:14]).reshape(3, 4)
    # pixel = centre + (m[0:2] X) / (m[2] X): P = [[1, 0, c0], [0, 1, c1], [0, 0, 1]] m.
    P = np.array([[1.0, 0.0, centre[0]], [0.0, 1.0, centre[1]], [0.0, 0.0, 1.0]]) @ m
    return seconds, image, P


def reference(P, u, v):
    """The exact integral of the trilinear field along the rays through pixels (u, v)."""
    M, p4 = P[:, :3], P[:, 3]
    source = -np.linalg.solve(M, p4)
    directions = np.linalg.solve(M, np.stack([u, v, np.ones_like(u)]))
    directions /= np.linalg.norm(directions, axis=0)
    lo, hi = origin - 0.5 * spacing, origin + (dims - 0.5) * spacing  # the voxels' outer faces
    with np.errstate(divide="ignore", invalid="ignore"):
        t_a = (lo[:, None] - source[:, None]) / directions
        t_b = (hi[:, None] - source[:, None]) / directions
    t0 = np.nanmax(np.minimum(t_a, t_b), axis=0)
    t1 = np.nanmin(np.maximum(t_a, t_b), axis=0)
    h = spacing.min() / 16.0
    flat = field.astype(np.float64).ravel()
    result = np.zeros(u.size)
    for r in range(u.size):
        if not t1[r] > t0[r]:
            continue
        n = int(np.ceil((t1[r] - t0[r]) / h))
        step = (t1[r] - t0[r]) / n
        t = t0[r] + (np.arange(n) + 0.5) * step
        index = (source[:, None] + directions[:, r:r + 1] * t - origin[:, None]) / spacing[:, None]
        index = np.clip(index, 0.0, (dims - 1)[:, None])
        base = np.minimum(np.floor(index).astype(np.int64), (dims - 2)[:, None])
        f = index - base
        total = np.zeros(n)
        for dz in (0, 1):
            for dy in (0, 1):
                for dx in (0, 1):
                    w = ((f[0] if dx else 1 - f[0]) * (f[1] if dy else 1 - f[1]) * (f[2] if dz else 1 - f[2]))
                    at = ((base[2] + dz) * dims[1] + base[1] + dy) * dims[0] + base[0] + dx
                    total += w * flat[at]
        result[r] = total.sum() * step
    return result


def relative_rms(image, ref, u, v):
    values = image[v.astype(int), u.astype(int)]
    return np.sqrt(np.mean((values - ref) ** 2)) / np.sqrt(np.mean(ref ** 2))


work = tempfile.mkdtemp(prefix="af_drr_")
header = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
          "DimSize = %d %d %d\nElementSpacing = %r %r %r\nOffset = %r %r %r\n"
          "TransformMatrix = 1 0 0 0 1 0 0 0 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n"
          % (tuple(dims) + tuple(spacing) + tuple(origin)))
with open(os.path.join(work, "ct.mha"), "wb") as f:
    f.write(header.encode() + field.astype("<f4").tobytes())

peers = {algorithm: run_plastimatch(algorithm, work) for algorithm in ("exact", "uniform")}
P = peers["exact"][2]
grid = np.arange(OFFSET, SIZE, STRIDE, dtype=float)
u, v = [a.ravel() for a in np.meshgrid(grid, grid)]
cache = args.reference_cache and os.path.join(args.reference_cache, "drr-%d-%d-%d.npy" % (SIZE, STRIDE, OFFSET))
if cache and os.path.exists(cache):
    ref = np.load(cache)
else:
    ref = reference(P, u, v)
    if cache:
        os.makedirs(args.reference_cache, exist_ok=True)
        np.save(cache, ref)

# plastimatch's output is the integral in cm (mm / 10); its rows are v, columns u (checked here).
rows = []
for algorithm, (seconds, image, _) in peers.items():
    rows.append(("plastimatch %s" % algorithm, seconds, relative_rms(10.0 * image, ref, u, v)))
    transposed = relative_rms(10.0 * image.T, ref, u, v)
    if transposed < rows[-1][2]:
        print("note: plastimatch's %s image reads transposed (%.2e against %.2e)" % (algorithm, transposed, rows[-1][2]))

volume = source_of(image_from_array(field, spacing, origin))
table = camera_table(P, (SIZE, SIZE))
camera = source_of(table)


def moved(dx):
    """P with the source moved sideways by dx mm (a new view of about the same size)."""
    shifted = P.copy()
    shifted[:, 3] -= dx * P[:, 0]
    return shifted


SETTINGS = [
    ("ours, defaults", {}),
    ("ours, antialiasing off", dict(Antialiasing="Off")),
    ("ours, 0.5 mm slices", dict(SliceSpacing=0.5)),
    ("ours, 2 mm slices", dict(SliceSpacing=2.0)),
    ("ours, 2 mm slices, antialiasing off", dict(SliceSpacing=2.0, Antialiasing="Off")),
    ("ours, tricubic", dict(Interpolation="Cubic B-Spline")),
    ("ours, pixel step 2", dict(PixelStep=2)),
    ("ours, pixel step automatic (0)", dict(PixelStep=0)),
]
for name, properties in SETTINGS:
    table.GetColumnByName("ProjectionMatrix").SetTuple(0, list(P.ravel()))
    table.Modified()
    pyramid = PerspectivePyramid(Input=volume, Camera=camera, **properties)
    rendering = OverProjection(Input=pyramid, Mode="Additive")
    algorithm = rendering.GetClientSideObject()
    algorithm.Update()  # the first view: the volume read and prepared once
    shifts = iter([1.0, -1.0] * args.repeats)

    def new_view():
        table.GetColumnByName("ProjectionMatrix").SetTuple(0, list(moved(next(shifts)).ravel()))
        table.Modified()
        algorithm.Update()

    seconds, _ = best_of(new_view, args.repeats)
    table.GetColumnByName("ProjectionMatrix").SetTuple(0, list(P.ravel()))
    table.Modified()
    algorithm.Update()
    out = algorithm.GetOutputDataObject(0)
    e = out.GetExtent()
    image = np.zeros((SIZE, SIZE))
    image[e[2]:e[3] + 1, e[0]:e[1] + 1] = vtk_to_numpy(out.GetPointData().GetArray("Rendering")).reshape(
        e[3] - e[2] + 1, e[1] - e[0] + 1)
    rows.append((name, seconds, relative_rms(image, ref, u, v)))
    Delete(rendering)
    Delete(pyramid)

print("A radiograph's new view: head CT %s voxels, %d x %d detector, SAD %g mm, SID %g mm, %d threads "
      "(vtkSMPTools %s)" % ("x".join(map(str, dims)), SIZE, SIZE, SAD, SID, os.cpu_count(),
                            vtkSMPTools.GetBackend()))
print("%-40s %12s %16s" % ("method", "new view", "relative RMS"))
for name, seconds, err in rows:
    print("%-40s %9.0f ms %16.2e" % (name, seconds * 1e3, err))
shutil.rmtree(work, ignore_errors=True)
