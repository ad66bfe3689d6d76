"""Measurements on AngioFusion outputs, and the test data they are made on, shared by the demo, the
pvpython tests and the benchmarks: images from numpy arrays (and back), labelled point sets (and
back), camera tables, rotations. Tests and benchmarks import it from scripts/ (see
Testing/Python/af_test_support.py)."""
import math
import os
import plistlib
import shutil
import sys
import tarfile
import tempfile
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy


def field_matrix(field_data, name, rows, cols, tuple_index=0):
    """A row-major matrix stored as one tuple of a field-data array."""
    array = field_data.GetArray(name)
    return np.array([array.GetComponent(tuple_index, c) for c in range(rows * cols)]).reshape(rows, cols)


def camera_table(P, size=(512, 512)):
    """A camera as Angiogram Camera's table: columns ProjectionMatrix (P, 3 x 4 row-major) and
    ImageSize (width, height); None leaves that column out (for bad-input tests)."""
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    from vtkmodules.vtkCommonDataModel import vtkTable
    table = vtkTable()
    for name, values in (("ProjectionMatrix", P), ("ImageSize", size)):
        if values is None:
            continue
        values = np.asarray(values, dtype=float).ravel()
        column = vtkDoubleArray()
        column.SetName(name)
        column.SetNumberOfComponents(len(values))
        column.InsertNextTuple(list(values))
        table.AddColumn(column)
    return table


def source_of(data):
    """A pipeline source holding `data` as it is (a TrivialProducer)."""
    from paraview.simple import TrivialProducer
    source = TrivialProducer()
    source.GetClientSideObject().SetOutput(data)
    return source


def image_from_array(values, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None,
                     name="ImageScalars", dtype=None, dimensions=None):
    """A vtkImageData with `values` as its point scalars `name`, copied (converted to `dtype` when
    given): `values` (z, y, x), or (rows, columns) for a one-slice image, or flat with `dimensions`
    (x, y, z); None gives the grid alone. Origin and spacing in mm; `direction` a 3x3 matrix whose
    columns are the index axes (None: the identity)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    image = vtkImageData()
    if dimensions is None:
        dimensions = tuple(np.shape(values)[::-1]) + (1,) * (3 - np.ndim(values))
    image.SetDimensions(*dimensions)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    if direction is not None:
        image.SetDirectionMatrix(*np.asarray(direction, dtype=float).ravel())
    if values is not None:
        array = numpy_to_vtk(np.asarray(values, dtype=dtype).ravel(), deep=True)
        array.SetName(name)
        image.GetPointData().SetScalars(array)
    return image


def volume_array(image, name=None):
    """An image's point array `name` (None: its scalars) as (z, y, x[, components]), not copied."""
    w, h, s = image.GetDimensions()
    data = image.GetPointData()
    values = vtk_to_numpy(data.GetScalars() if name is None else data.GetArray(name))
    return values.reshape((s, h, w) + values.shape[1:])


def sample_positions(image):
    """Scanner positions (mm) of an image's samples, (z, y, x, 3): origin + D (index * spacing)."""
    w, h, s = image.GetDimensions()
    d = image.GetDirectionMatrix()
    direction = np.array([[d.GetElement(r, c) for c in range(3)] for r in range(3)])
    k, j, i = np.mgrid[0:s, 0:h, 0:w]
    return np.array(image.GetOrigin()) + (np.stack([i, j, k], axis=-1) * np.array(image.GetSpacing())) @ direction.T


def labelled_points(points, labels=None):
    """A vtkPolyData of points (double precision) and their "Label" string array, as the filters
    that pair points by label expect: `points` a {label: (x, y, z)} dict, or positions with
    `labels` beside them (None: no "Label" array)."""
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    if isinstance(points, dict):
        points, labels = list(points.values()), list(points.keys())
    poly = vtkPolyData()
    p = vtkPoints()
    p.SetDataTypeToDouble()
    for x in points:
        p.InsertNextPoint(*x)
    poly.SetPoints(p)
    if labels is not None:
        names = vtkStringArray()
        names.SetName("Label")
        for label in labels:
            names.InsertNextValue(label)
        poly.GetPointData().AddArray(names)
    return poly


def labelled_point_source(points, labels=None):
    """labelled_points(points, labels) as a pipeline source (a TrivialProducer)."""
    return source_of(labelled_points(points, labels))


def points_by_label(poly):
    """{label: (x, y, z) as numpy} of a point set with a "Label" string array."""
    labels = poly.GetPointData().GetAbstractArray("Label")
    return {labels.GetValue(i): np.array(poly.GetPoint(i)) for i in range(poly.GetNumberOfPoints())}


def rotation_xyz(ax, ay, az):
    """R = Rz Ry Rx of angles about x, y and z in degrees (the phantom's FrameRotation convention)."""
    ax, ay, az = [math.radians(a) for a in (ax, ay, az)]
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    return rz @ ry @ rx


def black_view(width, height=None):
    """A render view of width x height pixels (square by default) on black, without orientation
    axes: for images read back and compared pixel by pixel."""
    from paraview.simple import CreateRenderView
    view = CreateRenderView()
    view.ViewSize = [width, height or width]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def view_pixels(view):
    """A render view's pixels as read back from its window (back buffer): (rows, columns, channels)
    uint8, row 0 at the bottom (VTK's order)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ReadFrontBufferOff()
    grab.Update()
    shot = grab.GetOutput()
    w, h, _ = shot.GetDimensions()
    return vtk_to_numpy(shot.GetPointData().GetScalars()).reshape(h, w, -1)


def write_png(path, pixels):
    """Write an (rows, columns[, 3]) uint8 array with row 0 at the top of the picture; returns the
    vtkImageData written (VTK's rows run upwards)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    rows, cols = pixels.shape[:2]
    channels = 1 if pixels.ndim == 2 else pixels.shape[2]
    image = vtkImageData()
    image.SetDimensions(cols, rows, 1)
    flat = np.ascontiguousarray(pixels[::-1]).reshape(rows * cols, channels)
    image.GetPointData().SetScalars(numpy_to_vtk(flat, deep=True))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()
    return image


def c_arm_camera(target, towards_source, down, distance, focal_pixels, size):
    """(P, K, R, C) of a C-arm: the source `distance` mm from `target` along `towards_source`,
    image rows along `down` (made perpendicular to the ray), focal length `focal_pixels`, the
    target on the centre of a width x height image."""
    forward = -np.asarray(towards_source, float) / np.linalg.norm(towards_source)
    v = np.asarray(down, float) - np.dot(down, forward) * forward
    v /= np.linalg.norm(v)
    R = np.array([np.cross(v, forward), v, forward])
    K = np.array([[focal_pixels, 0, 0.5 * (size[0] - 1)], [0, focal_pixels, 0.5 * (size[1] - 1)], [0, 0, 1]])
    C = np.asarray(target, float) - distance * forward
    return K @ np.c_[R, -R @ C], K, R, C


def image_array(image, name):
    """A 2D image's point array as (rows, columns): index [v, u]."""
    w, h, _ = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetArray(name)).reshape(h, w)


def pellets_from_truth(truth):
    """{label: frame position (mm)} for every pellet row of the phantom's truth table."""
    pellets = {}
    for row in range(truth.GetNumberOfRows()):
        if truth.GetColumnByName("Kind").GetValue(row) == "Pellet":
            pellets[truth.GetColumnByName("Label").GetValue(row)] = np.array(
                [truth.GetColumnByName(c).GetValue(row) for c in ("FrameX", "FrameY", "FrameZ")])
    return pellets


def pellet_centroid_errors(image, pellets, radius=12):
    """{label: distance (px)} between the centroid of 'Markers' around each pellet that lies at
    least `radius` px inside the image and the projection P X of its position."""
    markers = image_array(image, "Markers").astype(np.float64)
    h, w = markers.shape
    P = field_matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
    errors = {}
    for label, X in pellets.items():
        x = P @ np.append(X, 1.0)
        u, v = x[0] / x[2], x[1] / x[2]
        if not (radius <= u <= w - 1 - radius and radius <= v <= h - 1 - radius):
            continue
        u0, v0 = int(round(u)), int(round(v))
        window = markers[v0 - radius:v0 + radius + 1, u0 - radius:u0 + radius + 1]
        vv, uu = np.mgrid[v0 - radius:v0 + radius + 1, u0 - radius:u0 + radius + 1]
        total = window.sum()
        errors[label] = math.hypot((window * uu).sum() / total - u, (window * vv).sum() / total - v)
    return errors


def best_of(action, repeats=1):
    """(shortest wall time in seconds over `repeats` calls of action(), the last call's result)."""
    shortest, result = math.inf, None
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        result = action()
        shortest = min(shortest, time.perf_counter() - start)
    return shortest, result


def pose_error(found, truth, half=100.0):
    """(worst displacement in mm, rotation in degrees) between two frame-from-scanner matrices (4x4):
    the displacement is the largest over the corners of a cube of half-size `half` mm about the
    frame origin, each mapped from the frame to the scanner by `truth` and back by `found`."""
    corners = np.array([[x, y, z] for x in (-half, half) for y in (-half, half) for z in (-half, half)])
    scanner_from_frame = np.linalg.inv(truth)
    scanner = corners @ scanner_from_frame[:3, :3].T + scanner_from_frame[:3, 3]
    back = scanner @ found[:3, :3].T + found[:3, 3]
    r = found[:3, :3] @ scanner_from_frame[:3, :3]
    u, _, vt = np.linalg.svd(r)
    r = u @ vt
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(r) - 1.0) / 2.0))))
    return float(np.linalg.norm(back - corners, axis=1).max()), angle


def image_geometry(image):
    """(origin, scanner_from_index 3x3, dimensions) of a vtkImageData, direction included."""
    d = image.GetDirectionMatrix()
    direction = np.array([[d.GetElement(r, c) for c in range(3)] for r in range(3)])
    return (np.array(image.GetOrigin()), direction @ np.diag(image.GetSpacing()),
            np.array(image.GetDimensions()))


def clearly_cut_slices(image, scanner_from_frame, rods, diameter):
    """Slices of `image` that cut all three rods ((start, end) frame mm each, first, diagonal, second)
    inside the field of view, at least max(diameter, slice spacing) from the rod ends, with the
    sections at least 2 diameters + 1 pixel apart (nearer, the diagonal's section merges with a
    parallel rod's)."""
    origin, scanner_from_index, dims = image_geometry(image)
    index_from_scanner = np.linalg.inv(scanner_from_index)
    pixel = max(np.linalg.norm(scanner_from_index[:, 0]), np.linalg.norm(scanner_from_index[:, 1]))
    margin = max(diameter, np.linalg.norm(scanner_from_index[:, 2]))
    to_index = lambda p: index_from_scanner @ (scanner_from_frame[:3, :3] @ p + scanner_from_frame[:3, 3] - origin)
    slices = []
    for k in range(dims[2]):
        crossings = []
        for start, end in rods:
            a, b = to_index(np.asarray(start, float)), to_index(np.asarray(end, float))
            length = np.linalg.norm(np.subtract(end, start))
            if abs(b[2] - a[2]) < 1e-9:
                break
            t = (k - a[2]) / (b[2] - a[2])
            x = a + t * (b - a)
            if not (t * length >= margin and (1 - t) * length >= margin and 0 <= x[0] <= dims[0] - 1
                    and 0 <= x[1] <= dims[1] - 1):
                break
            crossings.append(scanner_from_index @ x)
        if len(crossings) == 3 and min(np.linalg.norm(crossings[1] - crossings[0]),
                                       np.linalg.norm(crossings[2] - crossings[1])) >= 2 * diameter + pixel:
            slices.append(k)
    return slices


def insert_rods(values, spacing, scanner_from_frame, localizers, value, samples=4):
    """Write the rods of `localizers` (frame-model dicts) into `values` (z, y, x; voxel centre
    (i, j, k) at (i, j, k) * spacing mm, identity direction) at `value`, each voxel mixed by the
    fraction of its samples^3 sub-samples inside a rod (partial volume)."""
    spacing = np.asarray(spacing, float)
    offsets = (np.arange(samples) + 0.5) / samples - 0.5
    sub = np.stack(np.meshgrid(offsets, offsets, offsets, indexing="ij"), -1).reshape(-1, 3)
    for loc in localizers:
        radius = 0.5 * loc["rod_diameter_mm"]
        for name in ("first", "diagonal", "second"):
            a, b = [scanner_from_frame[:3, :3] @ np.asarray(p, float) + scanner_from_frame[:3, 3]
                    for p in loc["rods"][name]]
            lo = np.floor((np.minimum(a, b) - radius) / spacing).astype(int) - 1
            hi = np.ceil((np.maximum(a, b) + radius) / spacing).astype(int) + 1
            lo = np.maximum(lo, 0)
            hi = np.minimum(hi, np.array(values.shape[::-1]) - 1)
            if np.any(hi < lo):
                continue
            k, j, i = np.mgrid[lo[2]:hi[2] + 1, lo[1]:hi[1] + 1, lo[0]:hi[0] + 1]
            centres = np.stack([i, j, k], -1).reshape(-1, 3) * spacing
            u = (b - a) / np.linalg.norm(b - a)
            length = np.linalg.norm(b - a)

            def inside(p):
                w = p - a
                t = w @ u
                return (np.linalg.norm(w - np.outer(t, u), axis=1) <= radius) & (t >= 0) & (t <= length)

            # Only voxels whose centre is within a voxel diagonal of the rod need sub-samples.
            w = centres - a
            t = w @ u
            near = (np.linalg.norm(w - np.outer(t, u), axis=1) <= radius + np.linalg.norm(spacing)) & \
                (t >= -radius) & (t <= length + radius)
            ii, jj, kk = i.ravel(), j.ravel(), k.ravel()
            for index in np.nonzero(near)[0]:
                fraction = inside(centres[index] + sub * spacing).mean()
                if fraction > 0:
                    x, y, z = ii[index], jj[index], kk[index]
                    values[z, y, x] = (1 - fraction) * values[z, y, x] + fraction * value
    return values


ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
PLUGIN = os.path.join(ROOT, "build/lib/paraview-5.11/plugins/AngioFusion/AngioFusion.so")


def benchmark_parser(render_help, plugin_required=False):
    """An argument parser with the options every benchmark takes (./run bench passes both):
    --plugin, the AngioFusion.so to load (by default the one built in build/, unless
    `plugin_required`), and --render, a flag whose meaning there `render_help` says."""
    import argparse
    parser = argparse.ArgumentParser()
    if plugin_required:
        parser.add_argument("--plugin", required=True)
    else:
        parser.add_argument("--plugin", default=PLUGIN)
    parser.add_argument("--render", action="store_true", help=render_help)
    return parser


def parse_and_load_plugin(parser, namespace):
    """The parsed arguments, with AngioFusion loaded from --plugin into `namespace` (globals())."""
    from paraview.simple import LoadPlugin
    args = parser.parse_args()
    LoadPlugin(args.plugin, remote=False, ns=namespace)
    return args


def centred_head_ct_image(dtype=np.float32, name="ImageScalars"):
    """The head CT as a vtkImageData centred on its own origin (point array `name` of `dtype`),
    with its spacing (x, y, z) mm and HU (z, y, x)."""
    hu, spacing = head_ct()
    origin = [-(hu.shape[2 - a] - 1) * spacing[a] / 2.0 for a in range(3)]
    return image_from_array(hu, spacing, origin, name=name, dtype=dtype), hu, spacing


def head_ct():
    """(HU as float32 (z, y, x), spacing (x, y, z) mm) of the InVesalius "Cranium" head CT."""
    path = os.path.join(ROOT, "data/invesalius/usr/share/doc/invesalius-examples/examples/Cranium.inv3")
    if not os.path.exists(path):
        sys.exit("run scripts/fetch-sample-data.sh first (%s is missing)" % path)
    work = tempfile.mkdtemp(prefix="af_head_ct_")
    try:
        with tarfile.open(path) as tar:
            tar.extractall(work)
        folder = os.path.join(work, os.listdir(work)[0])
        with open(os.path.join(folder, "main.plist"), "rb") as f:
            project = plistlib.load(f)
        hu = np.fromfile(os.path.join(folder, "matrix.dat"), dtype="<i2").reshape(project["matrix"]["shape"])
    finally:
        shutil.rmtree(work, ignore_errors=True)  # the extracted project (tens of MB) is not kept
    return hu.astype(np.float32), [float(s) for s in project["spacing"]]
