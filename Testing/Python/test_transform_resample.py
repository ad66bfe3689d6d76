"""Resample With Transform puts a moving volume into a fixed volume's grid: it reproduces an
analytic field on oblique grids far from the origin, overlays two phantom scans of the same head
in different frame poses (CT on CT, MR on CT) from their true FrameFromScanner, takes the
Landmark Registration's table on port 2, is timed and compared against vtkImageReslice in the
same run, and refuses bad input with a message and an empty output."""

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkTable
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkImagingCore import (vtkImageBSplineCoefficients, vtkImageBSplineInterpolator,
                                       vtkImageReslice)

from af_test_support import Checks, captured_messages, load_plugin, matrix, parse_args, undocumented_properties
from af_measure import best_of, image_from_array, labelled_point_source  # noqa: E402  (scripts/ is on the path once af_test_support is loaded)
from af_measure import rotation_xyz as rotation, sample_positions as grid_points, source_of as producer  # noqa: E402
from af_measure import volume_array as scalars  # noqa: E402

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()


def rigid(R, t):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = R, t
    return m


def make_image(dims, origin, spacing, direction, values=None):
    return image_from_array(values, spacing, origin, direction, "Intensity", np.float32, dims)


def apply(m, points):
    return points @ m[:3, :3].T + m[:3, 3]


def index_of(image, points):
    """Continuous index (i, j, k) of physical points in an image."""
    D = np.array([[image.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
    return ((points - np.array(image.GetOrigin())) @ D) / np.array(image.GetSpacing())


def inside(image, index, margin):
    dims = np.array(image.GetDimensions())
    return np.all((index >= margin) & (index <= dims - 1 - margin), axis=-1)


# 1. Geometry: a smooth field on an oblique moving grid 1e5 mm from the origin, resampled into an
#    oblique reference grid with another spacing; compare with the field at MovingFromFixed x_f.
far = np.array([1e5, -1e5, 5e4])
Dm, Df = rotation(10, -20, 35), rotation(-25, 15, 70)


def centred_grid(dims, spacing, direction):
    """An empty image of these dims and spacing whose centre is `far`."""
    half = (np.array(dims) - 1) * np.array(spacing) / 2
    return make_image(dims, far - direction @ half, spacing, direction)


moving_grid = centred_grid((56, 56, 44), (1.0, 1.0, 1.5), Dm)
centre = np.array([0.2, -0.4, 0.3]) + far
sigma = 6.0


def blob(points):
    return 1000.0 * np.exp(-((points - centre) ** 2).sum(axis=-1) / (2 * sigma ** 2)) - 300.0


moving_image = make_image(moving_grid.GetDimensions(), moving_grid.GetOrigin(), moving_grid.GetSpacing(), Dm,
                          blob(grid_points(moving_grid)))
fixed_from_moving = rigid(rotation(7, -5, 12), [3.3, -2.2, 4.1])
fixed_from_moving[:3, 3] += far - fixed_from_moving[:3, :3] @ far  # rotate about `far`
moving_from_fixed = np.linalg.inv(fixed_from_moving)
reference = centred_grid((24, 22, 20), (0.9, 0.8, 1.0), Df)
reference.GetPointData().SetScalars(numpy_to_vtk(np.zeros(24 * 22 * 20, dtype=np.float32), deep=True))
expected = blob(apply(moving_from_fixed, grid_points(reference)))
deep = inside(moving_grid, index_of(moving_grid, apply(moving_from_fixed, grid_points(reference))), 3)
checks.expect(deep.all(), "the reference grid lies inside the moving grid")
# Measured maximum errors (blob height 1000) rounded up.
bounds = {"Nearest": 100.0, "Linear": 15.0, "Cubic B-Spline": 0.06, "Catmull-Rom": 0.6}
moving_source, reference_source = producer(moving_image), producer(reference)
for kernel, bound in bounds.items():
    r = ResampleWithTransform(Input=moving_source, Reference=reference_source, Kernel=kernel,
                              Matrix=list(fixed_from_moving.ravel()))
    out = servermanager.Fetch(r)
    error = np.abs(scalars(out) - expected).max()
    print("geometry %-15s max |error| %.4f (blob height 1000)" % (kernel, error))
    checks.expect(error < bound, "%s: max error %.4f < %g" % (kernel, error, bound))
    Delete(r)
out_dir = np.array([[out.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
checks.expect(out.GetDimensions() == reference.GetDimensions() and np.allclose(out.GetOrigin(), reference.GetOrigin(), rtol=0, atol=1e-9)
              and np.allclose(out.GetSpacing(), reference.GetSpacing()) and np.abs(out_dir - Df).max() < 1e-12,
              "the output takes the reference's grid")
checks.expect(np.abs(matrix(out.GetFieldData(), "MovingFromFixed", 4, 4) - moving_from_fixed).max() < 1e-6,
              "the output carries MovingFromFixed")
checks.expect(out.GetPointData().GetScalars().GetName() == "Intensity"
              and out.GetPointData().GetScalars().GetDataTypeAsString() == "float", "float scalars named like the input")
# Invert: the same map given the other way round.
inverted = servermanager.Fetch(ResampleWithTransform(Input=moving_source, Reference=reference_source, Kernel="Catmull-Rom",
                                                     Matrix=list(moving_from_fixed.ravel()), Invert=1))
direct = servermanager.Fetch(ResampleWithTransform(Input=moving_source, Reference=reference_source, Kernel="Catmull-Rom",
                                                   Matrix=list(fixed_from_moving.ravel())))
checks.expect(np.abs(scalars(inverted) - scalars(direct)).max() < 1e-3, "Invert takes the matrix as MovingFromFixed")
# Without a reference the output keeps the input's grid; outside samples get the fill value.
own = servermanager.Fetch(ResampleWithTransform(Input=moving_source, Matrix=[1, 0, 0, 30, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                                                FillWithMinimum=0, OutsideValue=-5000.0))
checks.expect(own.GetDimensions() == moving_image.GetDimensions() and np.allclose(own.GetOrigin(), moving_image.GetOrigin()),
              "without a Reference the output keeps the input's grid")
shifted_index = index_of(moving_grid, grid_points(moving_grid) - [30.0, 0.0, 0.0])
outside = ~np.all((shifted_index >= -0.5 - 1e-6) & (shifted_index <= np.array(moving_grid.GetDimensions()) - 0.5 + 1e-6), axis=-1)
values = scalars(own)
checks.expect(outside.any() and (values[outside] == -5000.0).all() and (values[~outside] != -5000.0).all(),
              "exactly the samples beyond the half-voxel border get Outside Value")

# 2. Phantoms: the same head scanned in two frame poses. FixedFromMoving comes from the truth,
#    fixed = inverse(FrameFromScanner_fixed) FrameFromScanner_moving.
pose_fixed = dict(FrameRotation=[2.0, -1.5, 3.0], FrameTranslation=[1.5, -4.0, 6.0])
pose_moving = dict(FrameRotation=[6.0, 4.0, -8.0], FrameTranslation=[-6.0, 5.0, 2.0])
ct_fixed = StereotacticPhantom(Modality="CT", GenerateAngiograms=0, **pose_fixed)
ct_moving = StereotacticPhantom(Modality="CT", GenerateAngiograms=0, **pose_moving)
mr_fixed = StereotacticPhantom(Modality="MR", GenerateAngiograms=0, **pose_fixed)
mr_moving = StereotacticPhantom(Modality="MR", GenerateAngiograms=0, **pose_moving)
volumes = {name: servermanager.Fetch(p) for name, p in
           (("ct_fixed", ct_fixed), ("ct_moving", ct_moving), ("mr_fixed", mr_fixed), ("mr_moving", mr_moving))}
F = {name: matrix(v.GetFieldData(), "FrameFromScanner", 4, 4) for name, v in volumes.items()}
truth = np.linalg.inv(F["ct_fixed"]) @ F["ct_moving"]
truth_list = list(truth.ravel())
fixed_ct = scalars(volumes["ct_fixed"], "Intensity")
labels_fixed = scalars(volumes["ct_fixed"], "TissueLabel")
fixed_points = grid_points(volumes["ct_fixed"])
mapped = index_of(volumes["ct_moving"], apply(np.linalg.inv(truth), fixed_points))
head = (labels_fixed >= 1) & (labels_fixed <= 6) & inside(volumes["ct_moving"], mapped, 2)
print("head voxels compared: %d" % head.sum())


def mean_abs(values, reference):
    return float(np.abs(values - reference)[head].mean())


def ours(kernel, source, scalars_name="Intensity", transform=None):
    """(best time of 3 runs in s, the resampled values) of our filter on the fixed CT's grid."""
    props = dict(Input=source, Reference=OutputPort(ct_fixed, 0), Kernel=kernel, Scalars=["POINTS", scalars_name])
    if transform is None:
        props["Matrix"] = truth_list
    else:
        props["Transform"] = transform
    f = ResampleWithTransform(**props)
    f.UpdatePipeline()
    algorithm = f.GetClientSideObject()

    def run():
        algorithm.Modified()
        algorithm.Update()
        return algorithm.GetOutputDataObject(0)
    seconds, image = best_of(run, 3)
    values = scalars(image).copy()
    Delete(f)
    return seconds, values


unregistered = mean_abs(scalars(volumes["ct_moving"], "Intensity"), fixed_ct)
rows = []
for kernel in ("Nearest", "Linear", "Catmull-Rom", "Cubic B-Spline"):
    seconds, values = ours(kernel, OutputPort(ct_moving, 0))
    rows.append(("ResampleWithTransform " + kernel, seconds, mean_abs(values, fixed_ct)))
    if kernel == "Linear":
        ours_linear = values
    if kernel == "Catmull-Rom":
        ours_catmull = values
    if kernel == "Cubic B-Spline":
        ours_cubic = values

# ParaView's own way: vtkImageReslice with a vtkTransform (MovingFromFixed), the fixed grid as
# its information input; its cubic is Catmull-Rom. And VTK's B-spline interpolator.
moving_ct_image = volumes["ct_moving"]
transform = vtkTransform()
transform.SetMatrix(list(np.linalg.inv(truth).ravel()))


def reslice(mode, interpolator=None, input_image=moving_ct_image):
    rs = vtkImageReslice()
    rs.SetInputData(input_image)
    rs.SetInformationInput(volumes["ct_fixed"])
    rs.SetResliceTransform(transform)
    rs.SetBackgroundLevel(-1000.0)
    rs.SetOutputScalarType(10)  # VTK_FLOAT
    if interpolator is not None:
        rs.SetInterpolator(interpolator)
    else:
        getattr(rs, "SetInterpolationModeTo" + mode)()

    def run():
        rs.Modified()
        rs.Update()
        return rs.GetOutput()
    seconds, image = best_of(run, 3)
    return seconds, vtk_to_numpy(image.GetPointData().GetScalars()).reshape(fixed_ct.shape)


moving_ct_image.GetPointData().SetActiveScalars("Intensity")
for mode in ("NearestNeighbor", "Linear", "Cubic"):
    seconds, values = reslice(mode)
    rows.append(("vtkImageReslice " + mode, seconds, mean_abs(values, fixed_ct)))
    if mode == "Linear":
        reslice_linear = values
    if mode == "Cubic":
        reslice_cubic = values
coefficients = vtkImageBSplineCoefficients()
coefficients.SetInputData(moving_ct_image)
coefficients.SetSplineDegree(3)
bspline = vtkImageBSplineInterpolator()
bspline.SetSplineDegree(3)
prefilter_seconds, _ = best_of(lambda: (coefficients.Modified(), coefficients.Update()), 3)
seconds, values = reslice(None, bspline, coefficients.GetOutput())
rows.append(("vtkImageBSpline + Reslice", prefilter_seconds + seconds, mean_abs(values, fixed_ct)))

print("%-36s %9s %22s" % ("CT moving -> CT fixed (256x256x64)", "time ms", "mean |HU diff| in head"))
print("%-36s %9s %22.2f" % ("no resampling (poses differ)", "-", unregistered))
for name, seconds, error in rows:
    print("%-36s %9.1f %22.2f" % (name, 1000 * seconds, error))
best = dict((name, error) for name, _, error in rows)
checks.expect(best["ResampleWithTransform Cubic B-Spline"] < 0.2 * unregistered,
              "the overlay removes most of the pose difference (%.1f HU vs %.1f)" % (best["ResampleWithTransform Cubic B-Spline"], unregistered))
checks.expect(best["ResampleWithTransform Cubic B-Spline"] < 30.0, "mean |HU difference| in the head %.2f < 30" % best["ResampleWithTransform Cubic B-Spline"])
checks.expect(best["ResampleWithTransform Cubic B-Spline"] <= best["vtkImageReslice Cubic"] + 0.5,
              "the B-spline is at least as accurate as vtkImageReslice's cubic")
# Same kernels, same answer: trilinear and Catmull-Rom agree with vtkImageReslice in the head.
linear_diff = np.abs(ours_linear - reslice_linear)[head].max()
cubic_diff = np.abs(ours_catmull - reslice_cubic)[head].max()
print("max |ours - vtkImageReslice| in the head: linear %.4f HU, Catmull-Rom vs cubic %.4f HU" % (linear_diff, cubic_diff))
checks.expect(linear_diff < 0.05, "trilinear agrees with vtkImageReslice (%.4f HU)" % linear_diff)
checks.expect(cubic_diff < 0.05, "Catmull-Rom agrees with vtkImageReslice's cubic (%.4f HU)" % cubic_diff)

# MR moving onto the CT grid: compare with the MR scanned in the fixed pose, and the labels.
_, mr_on_ct = ours("Cubic B-Spline", OutputPort(mr_moving, 0))
mr_truth = scalars(volumes["mr_fixed"], "Intensity")
mr_error = mean_abs(mr_on_ct, mr_truth)
mr_unregistered = mean_abs(scalars(volumes["mr_moving"], "Intensity"), mr_truth)
print("MR moving -> CT fixed grid: mean |difference| %.2f a.u. (%.2f without resampling)" % (mr_error, mr_unregistered))
checks.expect(mr_error < 0.2 * mr_unregistered, "the MR overlays the CT grid (%.2f vs %.2f)" % (mr_error, mr_unregistered))
_, labels_on_ct = ours("Nearest", OutputPort(mr_moving, 0), "TissueLabel")
agreement = float((labels_on_ct == labels_fixed)[head].mean())
print("tissue labels of the MR on the CT grid agree with the CT's in %.2f%% of the head" % (100 * agreement))
checks.expect(agreement > 0.96, "labels agree in %.2f%% of the head" % (100 * agreement))

# 3. The chain: Landmark Registration of the pellets (scanner mm in both scans) on port 2.


def pellet_points(volume_proxy):
    table = servermanager.Fetch(volume_proxy, idx=5)
    rows = [row for row in range(table.GetNumberOfRows()) if table.GetColumnByName("Kind").GetValue(row) == "Pellet"]
    return labelled_point_source([[table.GetColumnByName(c).GetValue(row) for c in ("ScannerX", "ScannerY", "ScannerZ")]
                                  for row in rows], [table.GetColumnByName("Label").GetValue(row) for row in rows])


registration = LandmarkRegistration(Input=pellet_points(ct_moving), Fixed=pellet_points(ct_fixed))
found = matrix(servermanager.Fetch(registration).GetFieldData(), "FixedFromMoving", 4, 4)
checks.expect(np.abs(found - truth).max() < 1e-6, "the pellets give the true FixedFromMoving")
_, chained = ours("Cubic B-Spline", OutputPort(ct_moving, 0), transform=OutputPort(registration, 0))
chain_diff = np.abs(chained - ours_cubic).max()
checks.expect(chain_diff < 0.01, "the registration's table on port 2 gives the same overlay (max diff %.2e HU)" % chain_diff)

# 4. Bad input: a message that says what to fix, and an empty output.
empty_image = producer(vtkImageData())
nan_reference = producer(make_image((8, 8, 8), (0, 0, 0), (1.0, float("nan"), 1.0), np.eye(3), np.zeros(512)))
twelve = vtkTable()
short = vtkDoubleArray()
short.SetName("FixedFromMoving")
short.SetNumberOfComponents(12)
short.InsertNextTuple([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0])
twelve.GetFieldData().AddArray(short)
singular = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]
cases = [
    (dict(Input=empty_image), "holds no volume"),
    (dict(Input=moving_source, Matrix=singular), "not invertible"),
    (dict(Input=moving_source, Matrix=[1, 0, 0, float("nan"), 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]), "not finite"),
    (dict(Input=moving_source, Matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0.1, 1]), "last row"),
    (dict(Input=moving_source, Transform=OutputPort(registration, 0), TransformArrayName="Nope"), 'no numeric field-data array "Nope"'),
    (dict(Input=moving_source, Transform=producer(twelve)), "holds 12 values"),
    (dict(Input=moving_source, Reference=empty_image), "zero dimensions"),
    (dict(Input=moving_source, Reference=nan_reference), "the Reference's spacing along axis 1 is nan"),
]
for props, expected_text in cases:
    holder = {}

    def run():
        f = ResampleWithTransform(**props)
        f.UpdatePipeline()
        holder["points"] = servermanager.Fetch(f).GetNumberOfPoints()
        Delete(f)
    text = captured_messages(run)
    checks.expect(expected_text in text, "error names %r; got %r" % (expected_text, text[:300]))
    checks.expect(holder.get("points", -1) == 0, "%r: the output is empty" % expected_text)
text = captured_messages(lambda: ResampleWithTransform(Input=moving_source, OutsideValue=-7.0).UpdatePipeline())
checks.expect("Fill With Minimum" in text, "an Outside Value that is not used is reported; got %r" % text[:200])

# 5. The proxy: in the Stereotaxy menu, every visible property documented, traced by name.
from paraview import smtrace  # noqa: E402

prototype = servermanager.ProxyManager().GetPrototypeProxy("filters", "ResampleWithTransform")
menu = prototype.GetHints().FindNestedElementByName("ShowInMenu")
checks.expect(menu is not None and menu.GetAttribute("category") == "Stereotaxy", "the filter is in Stereotaxy")
checks.expect(prototype.GetXMLLabel() == "Resample With Transform", "its label is 'Resample With Transform'")
undocumented = undocumented_properties([prototype])
checks.expect(not undocumented, "undocumented properties: %s" % undocumented)
smtrace.start_trace()
traced = ResampleWithTransform(Input=moving_source, Reference=reference_source, Kernel="Catmull-Rom")
trace = smtrace.stop_trace()
checks.expect("ResampleWithTransform(" in trace and "Kernel = 'Catmull-Rom'" in trace,
              "the trace records the filter and its kernel by name")

checks.finish()
