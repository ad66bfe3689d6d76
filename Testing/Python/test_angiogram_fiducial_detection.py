"""Angiogram Fiducial Detection on the Stereotactic Phantom's four angiograms: every pellet found,
labelled as in the truth table and within 0.1 px of its projected position, with AngiogramNoise off
and on; an extra fake pellet (a painted disc) left unlabelled; an erased pellet reported missing; a
mirrored image labelled through its mirrored nominal camera; and bad input (no image, no blobs,
fewer than 6 pellets, a view without pellets, a model without pellets, no view, no pixel spacing, a
volume) answered by an error naming what to fix, not a crash."""
import builtins
import math
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import pellets_from_truth

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

# A small volume: only the angiograms matter here.
SMALL_VOLUME = dict(SliceDimensions=[32, 32], PixelSpacing=[8.0, 8.0], NumberOfSlices=4,
                    SliceSpacing=32.0, SliceThickness=32.0)
ACCURACY = 0.1  # px


def string_field(data, name):
    array = data.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if array is not None and array.GetNumberOfValues() else None


def truth_pixels(truth, view_name):
    """{label: (u, v)} of every pellet in the truth table for one angiogram."""
    label, kind = truth.GetColumnByName("Label"), truth.GetColumnByName("Kind")
    u, v = truth.GetColumnByName("u_" + view_name), truth.GetColumnByName("v_" + view_name)
    return {label.GetValue(r): np.array([u.GetValue(r), v.GetValue(r)])
            for r in range(truth.GetNumberOfRows()) if kind.GetValue(r) == "Pellet"}


def detections(output):
    """[(label, (u, v), residual, confidence, matched)] of the filter's output points."""
    pd = output.GetPointData()
    labels = pd.GetAbstractArray("Label")
    residual = vtk_to_numpy(pd.GetArray("Residual"))
    confidence = vtk_to_numpy(pd.GetArray("Confidence"))
    matched = vtk_to_numpy(pd.GetArray("Matched"))
    return [(labels.GetValue(i), np.array(output.GetPoint(i)[:2]), residual[i], confidence[i], matched[i])
            for i in range(output.GetNumberOfPoints())]


def check_detection(name, detector, expected, missing=(), extra_at=None, mirrored=False):
    """Every expected pellet found once, labelled, within ACCURACY px; `missing` not found; a blob
    near `extra_at` left unlabelled. Returns the worst error (px)."""
    start = time.perf_counter()
    output = servermanager.Fetch(detector)
    seconds = time.perf_counter() - start
    found = detections(output)
    if not found:
        checks.expect(False, "%s: no output points" % name)
        return math.inf
    fd = output.GetFieldData()
    by_label = {}
    for label, x, residual, confidence, matched in found:
        if label:
            checks.expect(label not in by_label, "%s: label %s used twice" % (name, label))
            by_label[label] = x
            checks.expect(matched == 1 and np.isfinite(residual) and 0 < confidence <= 1,
                          "%s: %s is matched with a residual and a confidence" % (name, label))
        else:
            checks.expect(matched == 0 and np.isnan(residual), "%s: an unmatched blob has no residual" % name)
    worst = 0.0
    for label, x in expected.items():
        if label in missing:
            checks.expect(label not in by_label, "%s: erased pellet %s is not reported" % (name, label))
            continue
        if label not in by_label:
            checks.expect(False, "%s: pellet %s not found" % (name, label))
            continue
        error = float(np.linalg.norm(by_label[label] - x))
        worst = builtins.max(worst, error)
        checks.expect(error <= ACCURACY, "%s: %s is %.3f px from its projection (bound %g)"
                      % (name, label, error, ACCURACY))
    checks.expect(len(by_label) == len(expected) - len(missing),
                  "%s: %d pellets labelled, expected %d" % (name, len(by_label), len(expected) - len(missing)))
    if missing:
        checks.expect(string_field(output, "MissingPellets") == ",".join(missing),
                      "%s: MissingPellets names %s; got %r" % (name, missing, string_field(output, "MissingPellets")))
    if extra_at is not None:
        near = [label for label, x, *_ in found if np.linalg.norm(x - extra_at) < 1.0]
        checks.expect(near == [""], "%s: the fake pellet is found and left unlabelled; got %r" % (name, near))
    checks.expect(fd.GetArray("DetectionProjectionMatrix") is not None
                  and fd.GetArray("DetectionProjectionMatrix").GetNumberOfComponents() == 12,
                  "%s: the verification DLT is field data" % name)
    checks.expect(fd.GetArray("ProjectionMatrix") is not None and string_field(output, "ViewName"),
                  "%s: the input's field data is copied" % name)
    checks.expect(int(fd.GetArray("DetectionMirrored").GetValue(0)) == int(mirrored),
                  "%s: DetectionMirrored is %d" % (name, int(mirrored)))
    # Ports 1 and 2: the matched pellets alone, in pixels and at their frame positions.
    pixels, frame = servermanager.Fetch(detector, idx=1), servermanager.Fetch(detector, idx=2)
    for port, points in ((1, pixels), (2, frame)):
        labels = points.GetPointData().GetAbstractArray("Label")
        names = [labels.GetValue(i) for i in range(points.GetNumberOfPoints())] if labels else []
        checks.expect(sorted(names) == sorted(by_label), "%s: port %d holds the matched pellets once each"
                      % (name, port))
    for i in range(frame.GetNumberOfPoints()):
        label = frame.GetPointData().GetAbstractArray("Label").GetValue(i)
        if label in PELLETS:
            checks.expect(np.allclose(frame.GetPoint(i), PELLETS[label]),
                          "%s: port 2 puts %s at its frame position" % (name, label))
    rms = fd.GetArray("DetectionRMSResidual").GetValue(0)
    print("%-34s %d pellets, worst %.4f px from the truth, DLT RMS %.4f px, %d blobs, %.2f s"
          % (name, len(by_label), worst, rms, len(found), seconds))
    return worst


def programmable(source, script):
    f = ProgrammableFilter(Input=source, OutputDataSetType="vtkImageData", CopyArrays=1)
    f.Script = script
    return f


EDIT_PRELUDE = """
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkFieldData
inp = self.GetInput(); out = self.GetOutput(); out.ShallowCopy(inp)
w, h, _ = inp.GetDimensions()
a = vtk_to_numpy(inp.GetPointData().GetArray("Unsubtracted")).reshape(h, w).astype(np.float64).copy()
def store(a):
    arr = numpy_to_vtk(a.ravel().astype(np.float32), deep=1); arr.SetName("Unsubtracted")
    out.GetPointData().AddArray(arr); out.GetPointData().SetActiveScalars("Unsubtracted")
def field(drop=(), replace=None):
    fd = vtkFieldData(); fd.DeepCopy(inp.GetFieldData())
    for name in drop:
        fd.RemoveArray(name)
    if replace is not None:
        fd.AddArray(replace)
    out.SetFieldData(fd)
"""

# All four angiograms, noise off and on.
worst = {}
for noise in (0.0, 0.02):
    phantom = StereotacticPhantom(AngiogramNoise=noise, **SMALL_VOLUME)
    truth = servermanager.Fetch(phantom, idx=5)
    PELLETS = pellets_from_truth(truth)
    for port in range(1, 5):
        image = servermanager.Fetch(phantom, idx=port)
        view_name = string_field(image, "ViewName")
        direction = string_field(image, "ViewDirection")
        expected = {label: x for label, x in truth_pixels(truth, view_name).items()
                    if label.startswith(direction + "-")}
        checks.expect(len(expected) == 8, "%s sees 8 pellets" % view_name)
        detector = AngiogramFiducialDetection(Input=OutputPort(phantom, port))
        worst[(view_name, noise)] = check_detection("%s, noise %g" % (view_name, noise), detector, expected)
        Delete(detector)
    if noise == 0.0:
        clean, clean_truth = phantom, truth
    else:
        Delete(phantom)

# The cases below edit PA_Left (port 1) and LAT_Right (port 4) of the noise-free phantom.
for port in (1, 4):
    image = servermanager.Fetch(clean, idx=port)
    view_name = string_field(image, "ViewName")
    direction = string_field(image, "ViewDirection")
    expected = {label: x for label, x in truth_pixels(clean_truth, view_name).items()
                if label.startswith(direction + "-")}

    # An extra fake pellet: a steel-like sphere painted inside both quadrilaterals.
    fake = np.array([243.3, 311.6])
    paint = programmable(OutputPort(clean, port), EDIT_PRELUDE + """
vv, uu = np.mgrid[0:h, 0:w]
r = 3.2
acc = np.zeros_like(a)
for su in range(4):
    for sv in range(4):
        rho2 = (uu + (su + 0.5) / 4 - 0.5 - %r) ** 2 + (vv + (sv + 0.5) / 4 - 0.5 - %r) ** 2
        acc += 1.6 * np.sqrt(np.clip(1 - rho2 / r ** 2, 0, None)) / 16
store(a + acc)
""" % tuple(fake))
    detector = AngiogramFiducialDetection(Input=paint)
    check_detection("%s with a fake pellet" % view_name, detector, expected, extra_at=fake)
    Delete(detector)
    Delete(paint)

    # One pellet erased: its own line integral ("Markers") taken out around it.
    erased_label = sorted(expected)[2]
    u, v = expected[erased_label]
    erase = programmable(OutputPort(clean, port), EDIT_PRELUDE + """
m = vtk_to_numpy(inp.GetPointData().GetArray("Markers")).reshape(h, w).astype(np.float64)
vv, uu = np.mgrid[0:h, 0:w]
near = (uu - %r) ** 2 + (vv - %r) ** 2 < 12 ** 2
store(np.where(near, a - m, a))
""" % (u, v))
    detector = AngiogramFiducialDetection(Input=erase)
    check_detection("%s without %s" % (view_name, erased_label), detector, expected,
                    missing=(erased_label,))
    Delete(detector)
    Delete(erase)

    # A mirrored image with its mirrored nominal camera as the orientation prior.
    mirror = programmable(OutputPort(clean, port), EDIT_PRELUDE + """
from vtkmodules.vtkCommonCore import vtkDoubleArray
store(a[:, ::-1])
m = vtk_to_numpy(inp.GetPointData().GetArray("Markers")).reshape(h, w)
arr = numpy_to_vtk(m[:, ::-1].ravel().astype(np.float32), deep=1); arr.SetName("Markers")
out.GetPointData().AddArray(arr)
P = vtk_to_numpy(inp.GetFieldData().GetArray("ProjectionMatrix")).reshape(3, 4)
F = np.array([[-1.0, 0, w - 1], [0, 1, 0], [0, 0, 1]])
Pm = vtkDoubleArray(); Pm.SetName("ProjectionMatrix"); Pm.SetNumberOfComponents(12)
Pm.InsertNextTuple((F @ P).ravel().tolist())
field(replace=Pm)
""")
    mirrored_expected = {label: np.array([511.0 - x[0], x[1]]) for label, x in expected.items()}
    detector = AngiogramFiducialDetection(Input=mirror, OrientationPrior="Input Projection Matrix")
    check_detection("%s mirrored, prior from its camera" % view_name, detector, mirrored_expected,
                    mirrored=True)
    Delete(detector)
    # With the view convention the mirror image of the labelling (equally good) is reported.
    detector = AngiogramFiducialDetection(Input=mirror)
    out = servermanager.Fetch(detector)
    equal = out.GetFieldData().GetArray("DetectionEquallyGood")
    checks.expect(equal is not None and equal.GetValue(0) > 1,
                  "%s mirrored, view convention: the symmetric labellings are counted" % view_name)
    Delete(detector)
    # Told that the image is mirrored, the view convention labels it the right way round.
    detector = AngiogramFiducialDetection(Input=mirror, MirroredImage=1)
    check_detection("%s mirrored, mirrored view convention" % view_name, detector, mirrored_expected,
                    mirrored=True)
    Delete(detector)
    Delete(mirror)


# Bad input: an error that names what to fix, no crash, an empty output.
def fails_with(name, proxy, words):
    text = captured_messages(lambda: proxy.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (name, words, text[-500:]))
    checks.expect(proxy.GetDataInformation(0).GetNumberOfPoints() == 0, "%s: the output is empty" % name)


pa = OutputPort(clean, 1)
empty = programmable(pa, "self.GetOutput().Initialize()")
fails_with("no image", AngiogramFiducialDetection(Input=empty), ["no image", "connect an angiogram"])
flat = programmable(pa, EDIT_PRELUDE + "store(np.full_like(a, 2.0))")
fails_with("no blobs", AngiogramFiducialDetection(Input=flat), ["no blobs", "pixel spacing"])
few = programmable(pa, EDIT_PRELUDE + """
m = vtk_to_numpy(inp.GetPointData().GetArray("Markers")).reshape(h, w).astype(np.float64)
vv, uu = np.mgrid[0:h, 0:w]
near = np.zeros_like(a, dtype=bool)
for u, v in %r:
    near |= (uu - u) ** 2 + (vv - v) ** 2 < 12 ** 2
store(np.where(near, a - m, a))
""" % [tuple(x) for label, x in sorted(truth_pixels(clean_truth, "PA_Left").items())
       if label in ("PA-A1", "PA-A2", "PA-P3")])
fails_with("five pellets left", AngiogramFiducialDetection(Input=few), ["6"])
fails_with("a view without pellets", AngiogramFiducialDetection(Input=pa, View="AP"),
           ["no pellets for view \"AP\"", "PA, LAT"])
fails_with("a model without pellets", AngiogramFiducialDetection(Input=pa, FrameModel="LeksellG"),
           ["\"LeksellG\" has no pellets", "choose a frame model with pellets"])
no_view = programmable(pa, EDIT_PRELUDE + "field(drop=('ViewDirection',))")
fails_with("no view", AngiogramFiducialDetection(Input=no_view), ["names no view", "set View"])
no_spacing = programmable(pa, EDIT_PRELUDE + "field(drop=('ImagerPixelSpacing',))")
fails_with("no pixel spacing", AngiogramFiducialDetection(Input=no_spacing),
           ["pixel spacing is unknown", "PixelSpacing"])
no_camera = programmable(pa, EDIT_PRELUDE + "field(drop=('ProjectionMatrix',))")
fails_with("no nominal camera", AngiogramFiducialDetection(Input=no_camera, OrientationPrior="Input Projection Matrix"),
           ["ProjectionMatrix", "View Convention"])
fails_with("a volume", AngiogramFiducialDetection(Input=OutputPort(clean, 0)), ["2D angiogram"])

# The same filter recovers once the input is fixed (no stale error state).
detector = AngiogramFiducialDetection(Input=no_spacing, PixelSpacing=0.4)
text = captured_messages(lambda: detector.UpdatePipeline())
checks.expect("ERROR" not in text, "PixelSpacing given by hand: no error; got %r" % text[-300:])
checks.expect(detector.GetDataInformation(0).GetNumberOfPoints() >= 8, "PixelSpacing given by hand: pellets found")

print("worst error over the four views: %.4f px (noise off), %.4f px (AngiogramNoise 0.02)"
      % (builtins.max(v for (n, s), v in worst.items() if s == 0.0), builtins.max(v for (n, s), v in worst.items() if s > 0)))
checks.finish()
