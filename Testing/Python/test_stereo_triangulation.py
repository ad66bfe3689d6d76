"""Stereo Triangulation on the phantom's true cameras: known 3D points (the frame's pellets, its rod
ends, the head's region centres and points inside the brain) projected into each angiogram with
0.3 px noise come back within their reported uncertainty at 3 and 7 degrees of stereo, better
than the rays' midpoint; a lateral pair shrinks the depth error; labels missing from a view are
handled; bad input is refused with a message."""
import math

import numpy as np
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkStringArray

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import field_matrix, labelled_points, source_of

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
SIGMA = 0.3  # px
VIEWS = ["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"]


def phantom_truth(stereo_angle):
    """({view name: P}, {label: frame mm}) of the phantom's default angiography geometry (512 x 512,
    0.4 mm pixels, 1000 mm to the detector, 750 mm to the isocentre) at the given stereo angle; a
    coarse volume and one ray per pixel keep it quick."""
    phantom = StereotacticPhantom(StereoAngle=stereo_angle, SliceDimensions=[32, 32], NumberOfSlices=4,
                                  PixelSpacing=[8.0, 8.0], SliceSpacing=40.0, SliceThickness=40.0,
                                  DetectorSubsamples=1)
    cameras = {}
    for port, name in enumerate(VIEWS, start=1):
        fd = servermanager.Fetch(phantom, idx=port).GetFieldData()
        checks.expect(fd.GetAbstractArray("ViewName").GetValue(0) == name, "port %d is %s" % (port, name))
        cameras[name] = field_matrix(fd, "ProjectionMatrix", 3, 4)
    truth = servermanager.Fetch(phantom, idx=5)
    column = lambda name: truth.GetColumnByName(name)
    points = {}
    for row in range(truth.GetNumberOfRows()):
        label = column("Label").GetValue(row)
        start = np.array([column(c).GetValue(row) for c in ("FrameX", "FrameY", "FrameZ")])
        if column("Kind").GetValue(row) in ("Pellet", "VesselJoint"):
            points[label] = start
        else:
            points[label + ":start"] = start
            points[label + ":end"] = np.array([column(c).GetValue(row) for c in ("FrameEndX", "FrameEndY", "FrameEndZ")])
    # The head's regions (ventricles, lesion, ...) and points inside the brain.
    fd = truth.GetFieldData()
    names, shapes = fd.GetAbstractArray("RegionNames"), fd.GetArray("RegionEllipsoids")
    rng = np.random.default_rng(3)
    for i in range(names.GetNumberOfValues()):
        shape = np.array([shapes.GetComponent(i, c) for c in range(15)])
        centre, semi, axes = shape[:3], shape[3:6], shape[6:].reshape(3, 3)
        points["%s-%d:centre" % (names.GetValue(i), i)] = centre
        if names.GetValue(i) == "Brain":
            for k in range(20):
                d = rng.normal(size=3)
                d *= rng.uniform(0, 0.9) / np.linalg.norm(d)
                points["Brain:%02d" % k] = centre + axes @ (semi * d)
    phantom_views = {name: cameras[name] for name in VIEWS}
    Delete(phantom)
    return phantom_views, points


def project(P, X):
    x = P @ np.append(X, 1.0)
    return x[:2] / x[2]


def view_points(name, P, pixels, matrix=True, labelled=True):
    """A TrivialProducer of 2D points (u, v, 0) with "Label", ProjectionMatrix and ViewName."""
    poly = labelled_points([(u, v, 0.0) for u, v in pixels.values()], list(pixels) if labelled else None)
    if matrix:
        array = vtkDoubleArray()
        array.SetName("ProjectionMatrix")
        array.SetNumberOfComponents(12)
        array.InsertNextTuple(list(np.asarray(P, dtype=float).ravel()))
        poly.GetFieldData().AddArray(array)
    name_array = vtkStringArray()
    name_array.SetName("ViewName")
    name_array.InsertNextValue(name)
    poly.GetFieldData().AddArray(name_array)
    return source_of(poly)


def triangulate(cameras, points, names, rng=None, drop=None, **properties):
    """Project `points` into the named views (noise if rng), triangulate; (polydata, table, messages)."""
    inputs = []
    for name in names:
        pixels = {}
        for label, X in points.items():
            if drop and drop(name, label):
                continue
            uv = project(cameras[name], X)
            pixels[label] = uv + (rng.normal(0.0, SIGMA, 2) if rng is not None else 0.0)
        inputs.append(view_points(name, cameras[name], pixels))
    result = {}

    def run():
        f = StereoTriangulation(Input=inputs, **properties)
        f.UpdatePipeline()
        result["poly"] = servermanager.Fetch(f)
        result["table"] = servermanager.Fetch(f, idx=1)
        Delete(f)

    messages = captured_messages(run)
    for source in inputs:
        Delete(source)
    return result["poly"], result["table"], messages


def arrays(poly):
    pd = poly.GetPointData()
    out = {"Label": [pd.GetAbstractArray("Label").GetValue(i) for i in range(poly.GetNumberOfPoints())],
           "X": np.array([poly.GetPoint(i) for i in range(poly.GetNumberOfPoints())])}
    for name in ("ReprojectionRMS", "DepthUncertainty", "LateralUncertainty", "StereoAngle", "Covariance",
                 "Residuals", "ViewCount"):
        a = pd.GetArray(name)
        out[name] = np.array([[a.GetComponent(i, c) for c in range(a.GetNumberOfComponents())]
                              for i in range(a.GetNumberOfTuples())])
    return out


def midpoint(cameras, names, pixels):
    """The point closest to the back-projected rays (the classical stereo 'intersection')."""
    A, b = np.zeros((3, 3)), np.zeros(3)
    for name in names:
        P = cameras[name]
        M = P[:, :3]
        source = -np.linalg.solve(M, P[:, 3])
        d = np.linalg.solve(M, np.append(pixels[name], 1.0))
        d /= np.linalg.norm(d)
        across = np.eye(3) - np.outer(d, d)
        A += across
        b += across @ source
    return np.linalg.solve(A, b)


# 1. Noise-free: exact recovery from a stereo pair, and the outputs' shape.
cameras7, points = phantom_truth(7.0)
poly, table, text = triangulate(cameras7, points, VIEWS[:2])
a = arrays(poly)
truth = np.array([points[label] for label in a["Label"]])
checks.expect(poly.GetNumberOfPoints() == len(points), "every label is triangulated (%d of %d)"
              % (poly.GetNumberOfPoints(), len(points)))
checks.expect(np.abs(a["X"] - truth).max() < 1e-6, "noise-free points are recovered (max error %.2e mm)"
              % np.abs(a["X"] - truth).max())
checks.expect(a["ReprojectionRMS"].max() < 1e-6, "noise-free reprojection RMS is 0")
checks.expect(a["Covariance"].shape[1] == 9 and a["Residuals"].shape[1] == 2, "Covariance has 9, Residuals 2 components")
residuals = poly.GetPointData().GetArray("Residuals")
checks.expect([residuals.GetComponentName(i) for i in range(2)] == VIEWS[:2], "Residuals' components are named by view")
checks.expect(table.GetNumberOfRows() == len(points) and table.GetColumnByName("DepthUncertainty") is not None
              and table.GetColumnByName("X") is not None, "the table holds one row per point")
checks.expect(abs(poly.GetFieldData().GetArray("PixelNoise").GetValue(0) - SIGMA) < 1e-12, "PixelNoise is recorded")
checks.expect(np.all(np.abs(a["StereoAngle"][:, 0] / 7.0 - 1.0) < 0.25), "StereoAngle is about 7 degrees (%.2f..%.2f)"
              % (a["StereoAngle"].min(), a["StereoAngle"].max()))

# 2. 0.3 px noise at 3 and 7 degrees: errors match the reported uncertainty; least squares beats
#    the midpoint in the image.
cameras3, _ = phantom_truth(3.0)
mean_depth = {}
for angle, cameras in ((3.0, cameras3), (7.0, cameras7)):
    rng = np.random.default_rng(int(angle))
    depth_z2, lateral_z2, chi2, ours, predicted = [], [], [], [], []
    same, mid, ours_rep, mid_rep = [], [], [], []
    sources = [-np.linalg.solve(cameras[n][:, :3], cameras[n][:, 3]) for n in VIEWS[:2]]
    for trial in range(12):
        poly, _, _ = triangulate(cameras, points, VIEWS[:2], rng=rng)
        a = arrays(poly)
        for i, label in enumerate(a["Label"]):
            e = a["X"][i] - points[label]
            C = a["Covariance"][i].reshape(3, 3)
            chi2.append(e @ np.linalg.solve(C, e))
            # Along the mean viewing direction against DepthUncertainty, across it against
            # LateralUncertainty (the RMS of two axes).
            d = sum((a["X"][i] - s) / np.linalg.norm(a["X"][i] - s) for s in sources)
            d /= np.linalg.norm(d)
            depth, lateral = a["DepthUncertainty"][i, 0], a["LateralUncertainty"][i, 0]
            depth_z2.append((d @ e) ** 2 / depth ** 2)
            lateral_z2.append(np.sum((e - (d @ e) * d) ** 2) / (2 * lateral ** 2))
            predicted.append(depth)
            ours.append(np.linalg.norm(e))
    # The midpoint on the same kind of noisy pixels, with our solution on exactly those pixels.
    for trial in range(6):
        noisy = {name: {label: project(cameras[name], X) + rng.normal(0.0, SIGMA, 2) for label, X in points.items()}
                 for name in VIEWS[:2]}
        inputs = [view_points(name, cameras[name], noisy[name]) for name in VIEWS[:2]]
        f = StereoTriangulation(Input=inputs)
        a = arrays(servermanager.Fetch(f))
        for i, label in enumerate(a["Label"]):
            m = midpoint(cameras, VIEWS[:2], {name: noisy[name][label] for name in VIEWS[:2]})
            rep = lambda Y: sum(np.sum((project(cameras[n], Y) - noisy[n][label]) ** 2) for n in VIEWS[:2])
            ours_rep.append(rep(a["X"][i]))
            mid_rep.append(rep(m))
            mid.append(np.linalg.norm(m - points[label]))
            same.append(np.linalg.norm(a["X"][i] - points[label]))
        Delete(f)
        for source in inputs:
            Delete(source)
    depth_ratio = math.sqrt(np.mean(depth_z2))
    lateral_ratio = math.sqrt(np.mean(lateral_z2))
    mean_depth[angle] = float(np.mean(predicted))
    print("stereo %.0f deg: depth error / DepthUncertainty RMS %.3f, lateral %.3f, mean chi2 %.3f (expect 3), "
          "mean DepthUncertainty %.3f mm, RMS 3D error %.3f mm; on the same pixels as the midpoint %.3f mm "
          "(midpoint %.3f mm), reprojection RMS %.4f px (midpoint %.4f px)"
          % (angle, depth_ratio, lateral_ratio, np.mean(chi2), mean_depth[angle],
             math.sqrt(np.mean(np.square(ours))), math.sqrt(np.mean(np.square(same))),
             math.sqrt(np.mean(np.square(mid))),
                                           math.sqrt(np.mean(ours_rep) / 2), math.sqrt(np.mean(mid_rep) / 2)))
    checks.expect(0.8 < depth_ratio < 1.2, "%g degrees: depth errors match DepthUncertainty (%.3f)" % (angle, depth_ratio))
    checks.expect(0.8 < lateral_ratio < 1.2, "%g degrees: lateral errors match the covariance (%.3f)" % (angle, lateral_ratio))
    checks.expect(2.4 < np.mean(chi2) < 3.6, "%g degrees: mean chi2 %.3f is about 3" % (angle, np.mean(chi2)))
    checks.expect(all(o <= m + 1e-9 for o, m in zip(ours_rep, mid_rep)),
                  "%g degrees: no midpoint reprojects better than the least-squares point" % angle)
ratio = mean_depth[3.0] / mean_depth[7.0]
print("DepthUncertainty 3 degrees / 7 degrees: %.3f (7/3 = 2.333)" % ratio)
checks.expect(abs(ratio - 7.0 / 3.0) < 0.12, "depth uncertainty at 3 degrees is about 7/3 of 7 degrees' (%.3f)" % ratio)

# 3. Four views (PA and lateral pairs) pin the depth down; labels missing from some views.
poly, _, _ = triangulate(cameras7, points, VIEWS, rng=np.random.default_rng(9))
four = arrays(poly)
print("four views: median DepthUncertainty %.3f mm, LateralUncertainty %.3f mm"
      % (np.median(four["DepthUncertainty"]), np.median(four["LateralUncertainty"])))
checks.expect(np.median(four["DepthUncertainty"]) < 0.2 * mean_depth[7.0],
              "four views: median depth uncertainty %.3f mm, far below the pair's %.3f mm"
              % (np.median(four["DepthUncertainty"]), mean_depth[7.0]))
lat_only = lambda name, label: name.startswith("PA") and label.startswith("LAT-")
poly, _, text = triangulate(cameras7, points, VIEWS, drop=lat_only)
a = arrays(poly)
row = a["Label"].index("LAT-L1")
checks.expect(a["ViewCount"][row, 0] == 2 and np.isnan(a["Residuals"][row, 0]) and np.isnan(a["Residuals"][row, 1]),
              "a label missing from the PA views is triangulated from the lateral pair, NaN residuals in PA")
checks.expect(np.linalg.norm(a["X"][row] - points["LAT-L1"]) < 1e-6, "and recovered exactly")

# 4. Bad input: an error (or a warning naming what is left out), empty output, no crash.
pa = {label: X for label, X in list(points.items())[:6]}
pixels = {name: {label: project(cameras7[name], X) for label, X in pa.items()} for name in VIEWS[:2]}


def expect_message(inputs, expected, what, empty=True, **properties):
    result = {}

    def run():
        f = StereoTriangulation(Input=inputs, **properties)
        f.UpdatePipeline()
        result["n"] = servermanager.Fetch(f).GetNumberOfPoints()
        Delete(f)

    text = captured_messages(run)
    checks.expect(expected in text, "%s: the message names %r; got %r" % (what, expected, text[:300]))
    if empty:
        checks.expect(result.get("n", 0) == 0, "%s: the output is empty" % what)
    return result.get("n", 0)


left = lambda px=None, **kw: view_points("PA_Left", cameras7["PA_Left"], px or pixels["PA_Left"], **kw)
right = lambda px=None, **kw: view_points("PA_Right", cameras7["PA_Right"], px or pixels["PA_Right"], **kw)
expect_message([], "0 view(s) connected", "no view")
expect_message([left()], "1 view(s) connected", "one view")
expect_message([left(), right(matrix=False)], "ProjectionMatrix", "a missing ProjectionMatrix")
nan_pixels = dict(pixels["PA_Right"])
nan_pixels[next(iter(nan_pixels))] = np.array([float("nan"), 3.0])
expect_message([left(), right(nan_pixels)], "non-finite pixel", "a NaN pixel")
renamed = {"X" + label: uv for label, uv in pixels["PA_Right"].items()}
expect_message([left(), right(renamed)], "no label is seen in two views", "mismatched labels")
expect_message([left(), left()], "parallel", "the same view twice")
expect_message([left(), right()], "PixelNoise must be positive", "zero pixel noise", PixelNoise=0.0)
expect_message([left(), right(labelled=False)], '"Label"', "a missing Label array")
extra = dict(pixels["PA_Right"])
extra["OnlyHere"] = np.array([10.0, 20.0])
n = expect_message([left(), right(extra)], "'OnlyHere'", "a label in one view only", empty=False)
checks.expect(n == len(pa), "the other labels are still triangulated (%d)" % n)
bad = np.array(cameras7["PA_Right"])
bad[:, :3] = 0.0
expect_message([left(), view_points("PA_Right", bad, pixels["PA_Right"])], "singular", "a singular matrix")

checks.finish()
