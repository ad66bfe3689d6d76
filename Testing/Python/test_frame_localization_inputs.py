"""Frame Localization's inputs and outputs: an occluded rod, picked sections instead of detection, a
user's frame file, the transform models, the output geometries, and bad input (no rods, wrong frame
model, missing file, NaN spacing, a picked point between slices) answered by a message, not a crash."""
import builtins
import json
import os
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import field_matrix, image_geometry, pose_error

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(GenerateAngiograms=0, NoiseStandardDeviation=20)
phantom_image = servermanager.Fetch(phantom)
truth = field_matrix(phantom_image.GetFieldData(), "FrameFromScanner", 4, 4)
model = json.loads(phantom_image.GetFieldData().GetAbstractArray("FrameModel").GetValue(0))
localizers = {l["name"]: l for l in model["localizers"]}
origin, scanner_from_index, dims = image_geometry(phantom_image)


def frame_from_scanner(source):
    fd = servermanager.Fetch(source, idx=1).GetFieldData()
    return field_matrix(fd, "FrameFromScanner", 4, 4) if fd.GetArray("FrameFromScanner") else None


def programmable(source, script):
    f = ProgrammableFilter(Input=source, OutputDataSetType="vtkImageData", CopyArrays=1)
    f.Script = script
    return f


def fails_with(proxy, words, name):
    text = captured_messages(lambda: proxy.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (name, words, text[-400:]))
    return text


# An occluded rod: the anterior localizer's second rod is blanked out (air) in the volume.
rod = localizers["Anterior"]["rods"]["second"]
scanner_rod = [(np.linalg.inv(truth) @ np.r_[p, 1.0])[:3].tolist() for p in rod]
occlude = programmable(phantom, """
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
out = self.GetOutput(); out.ShallowCopy(self.GetInput())
a = vtk_to_numpy(self.GetInput().GetPointData().GetScalars()).copy()
o, s, d = np.array(out.GetOrigin()), np.array(out.GetSpacing()), out.GetDimensions()
k, j, i = np.meshgrid(range(d[2]), range(d[1]), range(d[0]), indexing='ij')
p = np.stack([o[0] + i * s[0], o[1] + j * s[1], o[2] + k * s[2]], -1).reshape(-1, 3)
a0, a1 = np.array(%r), np.array(%r)
u = (a1 - a0) / np.linalg.norm(a1 - a0)
w = p - a0
dist = np.linalg.norm(w - np.outer(w @ u, u), axis=1)
a[dist < 4.0] = -1000
from vtkmodules.util.numpy_support import numpy_to_vtk
arr = numpy_to_vtk(a, deep=1); arr.SetName(self.GetInput().GetPointData().GetScalars().GetName())
out.GetPointData().SetScalars(arr)
""" % tuple(scanner_rod))
occluded = FrameLocalization(Input=occlude)
text = captured_messages(lambda: occluded.UpdatePipeline())
checks.expect('localizer "Anterior" is not found, although' in text and "frame model file without it" in text,
              "an occluded rod refuses the fit, naming the localizer and what to do; got %r" % text[-400:])
checks.expect(frame_from_scanner(occluded) is None, "a refused fit leaves the outputs empty")
# A frame model without the anterior plate: the two lateral localizers locate the frame.
lateral = dict(model, name="LateralOnly", localizers=[l for l in model["localizers"] if l["name"] != "Anterior"])
lateral_path = os.path.join(tempfile.mkdtemp(), "lateral.json")
with open(lateral_path, "w") as f:
    json.dump(lateral, f)
two_plates = FrameLocalization(Input=occlude, FrameModel="File", FrameModelFile=lateral_path)
found = frame_from_scanner(two_plates)
checks.expect(found is not None, "two localizers locate the frame when the model has only those")
if found is not None:
    worst, angle = pose_error(found, truth)
    print("occluded anterior rod, lateral-only model: frame %.3f mm / %.4f deg" % (worst, angle))
    checks.expect(worst <= 0.2 and angle <= 0.1, "occluded rod: %.3f mm / %.4f deg" % (worst, angle))

# Picked sections: the exact rod crossings of every fourth slice, as a user would pick them.
picked = vtkPolyData()
points = vtkPoints()
points.SetDataTypeToDouble()
scanner_from_frame = np.linalg.inv(truth)
normal = np.cross(scanner_from_index[:, 0], scanner_from_index[:, 1])
for k in range(8, 56, 4):
    centre = origin + scanner_from_index @ np.array([0.0, 0.0, k])
    for name in ("Right", "Left", "Anterior"):
        for r in ("first", "diagonal", "second"):
            a, b = [(scanner_from_frame @ np.r_[p, 1.0])[:3] for p in localizers[name]["rods"][r]]
            t = normal @ (centre - a) / (normal @ (b - a))
            points.InsertNextPoint(*(a + t * (b - a)))
picked.SetPoints(points)
picks = TrivialProducer()
picks.GetClientSideObject().SetOutput(picked)
by_hand = FrameLocalization(Input=phantom, PickedSections=picks)
found = frame_from_scanner(by_hand)
checks.expect(found is not None, "picked sections locate the frame")
if found is not None:
    worst, angle = pose_error(found, truth)
    print("picked sections: frame %.2e mm / %.2e deg" % (worst, angle))
    checks.expect(worst <= 1e-6 and angle <= 1e-6, "exact picks give the exact frame: %g mm" % worst)
points.InsertNextPoint(*(origin + scanner_from_index @ np.array([10.0, 10.0, 20.5])))
picked.Modified()
picks.MarkModified(picks)
fails_with(by_hand, ["not on a slice"], "a picked point between slices")

# The outputs: geometry rewritten exactly, sections labelled, a table per slice.
localization = FrameLocalization(Input=phantom)
rewritten = servermanager.Fetch(localization, idx=0)
sections = servermanager.Fetch(localization, idx=1)
slices = servermanager.Fetch(localization, idx=2)
found = field_matrix(sections.GetFieldData(), "FrameFromScanner", 4, 4)
o2, a2, d2 = image_geometry(rewritten)
index = np.array([17.0, 201.0, 33.0])
scanner = origin + scanner_from_index @ index
checks.expect(np.allclose(o2 + a2 @ index, found[:3, :3] @ scanner + found[:3, 3], atol=1e-6),
              "the rewritten geometry maps every voxel to its frame position")
checks.expect(list(d2) == list(dims), "rewriting keeps the voxels")
labels = sections.GetPointData().GetAbstractArray("Label")
names = {labels.GetValue(i) for i in range(sections.GetNumberOfPoints())}
checks.expect({"Right/first", "Right/diagonal", "Left/second", "Anterior/diagonal"} <= names,
              "sections are labelled localizer/rod")
for column in ("Slice", "Sections", "RMSResidual", "HasTransform", "DeviationMm", "FrameFromScanner"):
    checks.expect(slices.GetRowData().GetArray(column) is not None, "slice table has %s" % column)
deviation = vtk_to_numpy(slices.GetRowData().GetArray("DeviationMm"))
checks.expect(np.nanmax(deviation) < 1.0, "no slice moves more than 1 mm (%.3f)" % np.nanmax(deviation))
localization.UpdatePropertyInformation()
info = localization.GetPropertyValue("LocalizationInfo")
checks.expect("residual RMS" in info and "Right" in info, "the info panel summarises: %r" % info)

# Resampled to frame axes: rods at their model positions, axis-aligned grid.
resampled_filter = FrameLocalization(Input=phantom, FrameModel="AngioFusionPhantom",
                                     OutputGeometry="Resample To Frame Axes")
resampled = servermanager.Fetch(resampled_filter)
o3, a3, d3 = image_geometry(resampled)
checks.expect(np.allclose(a3, np.eye(3) * phantom_image.GetSpacing()[0]), "frame-axes grid is axis aligned")
values = vtk_to_numpy(resampled.GetPointData().GetScalars()).reshape(d3[2], d3[1], d3[0])
for name in ("Right", "Left", "Anterior"):
    for r in ("first", "diagonal", "second"):
        mid = np.mean(localizers[name]["rods"][r], axis=0)
        i, j, k = np.rint(np.linalg.solve(a3, mid - o3)).astype(int)
        checks.expect(values[k, j, i] > 1000, "%s/%s rod at its model position in frame axes (%.0f HU)"
                      % (name, r, values[k, j, i]))

# A cropped volume whose extent does not start at 0 (slices 6..59, rows 10..245).
cropped = ExtractSubset(Input=phantom, VOI=[0, 255, 10, 245, 6, 59])
found = frame_from_scanner(FrameLocalization(Input=cropped))
checks.expect(found is not None, "a cropped volume is localised")
if found is not None:
    worst, angle = pose_error(found, truth)
    checks.expect(worst <= 0.2 and angle <= 0.1, "extent not starting at 0: %.3f mm / %.4f deg" % (worst, angle))

# Similarity and affine fits of a calibrated scan: scale 1, the same frame.
for model_name in ("Similarity", "Affine"):
    fit = FrameLocalization(Input=phantom, TransformModel=model_name)
    fd = servermanager.Fetch(fit, idx=1).GetFieldData()
    worst, angle = pose_error(field_matrix(fd, "FrameFromScanner", 4, 4), truth)
    checks.expect(worst <= 0.3, "%s fit: %.3f mm" % (model_name, worst))
    if model_name == "Similarity":
        checks.near(fd.GetArray("Scale").GetValue(0), 1.0, 2e-3, "similarity scale")

# Two scans localised in one frame overlay without landmarks: an MR with the frame in another pose,
# resampled onto the CT's frame grid, matches the MR scanned in the CT's pose.
mr_moved = StereotacticPhantom(GenerateAngiograms=0, Modality="MR", FrameRotation=[6, 4, -8],
                               FrameTranslation=[-6, 5, 2])
mr_here = StereotacticPhantom(GenerateAngiograms=0, Modality="MR")
overlay = ResampleWithTransform(Input=OutputPort(FrameLocalization(Input=mr_moved), 0),
                                Reference=OutputPort(localization, 0))
moved = vtk_to_numpy(servermanager.Fetch(overlay).GetPointData().GetScalars())
here = vtk_to_numpy(servermanager.Fetch(mr_here).GetPointData().GetScalars())
before = vtk_to_numpy(servermanager.Fetch(mr_moved).GetPointData().GetScalars())
head = here > 50
after_error, before_error = np.abs(moved - here)[head].mean(), np.abs(before - here)[head].mean()
print("MR onto the CT by the frame: mean difference %.1f (unregistered %.1f)" % (after_error, before_error))
checks.expect(after_error < 0.2 * before_error, "frame coordinates overlay two scans: %.1f vs %.1f"
              % (after_error, before_error))

# A user's frame file: the phantom's model written out and read back.
folder = tempfile.mkdtemp()
path = os.path.join(folder, "MyFrame.json")
with open(path, "w") as f:
    json.dump(dict(model, name="MyFrame"), f)
from_file = FrameLocalization(Input=phantom, FrameModel="File", FrameModelFile=path)
fd = servermanager.Fetch(from_file, idx=1).GetFieldData()
checks.expect(fd.GetAbstractArray("FrameModelName").GetValue(0) == "MyFrame", "the file's model is used")

# Bad input.
fails_with(FrameLocalization(Input=phantom, FrameModel="File", FrameModelFile=os.path.join(folder, "none.json")),
           ["none.json"], "a missing frame file")
with open(os.path.join(folder, "broken.json"), "w") as f:
    f.write('{"format": "angiofusion-frame-model", "version": 1, "units": "mm", "name": "X", "localizers": [')
fails_with(FrameLocalization(Input=phantom, FrameModel="File", FrameModelFile=os.path.join(folder, "broken.json")),
           ["broken.json"], "a malformed frame file")
for wrong in ("LeksellG", "BRW"):
    fails_with(FrameLocalization(Input=phantom, FrameModel=wrong),
               [wrong, "frame model", "this looks like the AngioFusion phantom's frame: set FrameModel to AngioFusionPhantom"],
               "the wrong frame model (%s)" % wrong)
# The sections table says why a section is not used.
sections = servermanager.Fetch(FrameLocalization(Input=phantom), idx=1)
excluded = sections.GetPointData().GetAbstractArray("Excluded")
checks.expect(excluded is not None, "the sections carry an Excluded column")
if excluded is not None:
    used = vtk_to_numpy(sections.GetPointData().GetArray("Used"))
    reasons = [excluded.GetValue(i) for i in range(sections.GetNumberOfPoints())]
    checks.expect(builtins.all((r == "") == bool(u) for r, u in zip(reasons, used)),
                  "a section is used exactly when no reason excludes it")
wavelet = Wavelet()
fails_with(FrameLocalization(Input=wavelet), ["names no frame model"], "a volume without a frame model")
fails_with(FrameLocalization(Input=wavelet, FrameModel="AngioFusionPhantom", Modality="CT"),
           ["rod sections"], "a volume without rods")
nan_spacing = programmable(phantom, "out = self.GetOutput(); out.ShallowCopy(self.GetInput()); "
                                    "out.SetSpacing(1.0, float('nan'), 2.0)")
fails_with(FrameLocalization(Input=nan_spacing), ["spacing"], "NaN spacing")
fails_with(FrameLocalization(Input=phantom, CollinearityTolerance=0.0), ["CollinearityTolerance"],
           "a zero tolerance")
checks.finish()
