"""Landmark Registration pairs labelled points, recovers a known transform, maps targets with their
predicted error, agrees with VTK's vtkLandmarkTransform on noisy pairs, and refuses bad input."""
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonTransforms import vtkLandmarkTransform

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import labelled_point_source as point_set, rotation_xyz as rotation  # noqa: E402

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()


rng = np.random.default_rng(5)
moving = rng.uniform(-70, 70, size=(12, 3)) + [500.0, -300.0, 200.0]
labels = ["F%02d" % i for i in range(12)]
R, t = rotation(12, -25, 160), np.array([-40.0, 15.0, 900.0])
fixed = moving @ R.T + t
# Shuffle the fixed set and add an extra label: pairing is by label, not order.
order = rng.permutation(12)
extra_fixed = np.vstack([fixed[order], [[0, 0, 0]]])
extra_labels = [labels[i] for i in order] + ["Unpaired"]
targets = point_set([[500, -300, 200], [560, -250, 260]])
reg = LandmarkRegistration(Input=point_set(moving, labels), Fixed=point_set(extra_fixed, extra_labels),
                           Targets=targets)
text = captured_messages(lambda: reg.UpdatePipeline())
checks.expect("Unpaired" in text, "an unpaired label is reported; got %r" % text[:200])
table = servermanager.Fetch(reg)
fd = table.GetFieldData()
M = np.array([fd.GetArray("FixedFromMoving").GetComponent(0, i) for i in range(16)]).reshape(4, 4)
checks.expect(np.abs(M[:3, :3] - R).max() < 1e-9 and np.abs(M[:3, 3] - t).max() < 1e-6, "the transform is recovered")
checks.expect(table.GetNumberOfRows() == 12, "one row per pair")
checks.expect(fd.GetArray("FRE").GetValue(0) < 1e-6, "FRE is zero without noise")
out = servermanager.Fetch(reg, idx=1)
mapped = np.array([out.GetPoint(i) for i in range(out.GetNumberOfPoints())])
checks.expect(np.abs(mapped[0] - (R @ [500, -300, 200] + t)).max() < 1e-6, "targets are mapped into the fixed space")
checks.expect(out.GetPointData().GetArray("PredictedTRE") is not None, "targets carry PredictedTRE")

# Noisy pairs: the same rigid fit as VTK's vtkLandmarkTransform (least squares, rigid body).
noisy = fixed + rng.normal(0, 0.5, size=fixed.shape)
reg2 = LandmarkRegistration(Input=point_set(moving, labels), Fixed=point_set(noisy, labels))
fd2 = servermanager.Fetch(reg2).GetFieldData()
ours = np.array([fd2.GetArray("FixedFromMoving").GetComponent(0, i) for i in range(16)]).reshape(4, 4)
vtk_fit = vtkLandmarkTransform()
vtk_fit.SetModeToRigidBody()
src, dst = vtkPoints(), vtkPoints()
src.SetDataTypeToDouble()
dst.SetDataTypeToDouble()
for a, b in zip(moving, noisy):
    src.InsertNextPoint(*a)
    dst.InsertNextPoint(*b)
vtk_fit.SetSourceLandmarks(src)
vtk_fit.SetTargetLandmarks(dst)
vtk_fit.Update()
theirs = np.array([[vtk_fit.GetMatrix().GetElement(r, c) for c in range(4)] for r in range(4)])
checks.expect(np.abs(ours - theirs).max() < 1e-6, "the rigid fit equals vtkLandmarkTransform's (max diff %.2e)" % np.abs(ours - theirs).max())
fre = fd2.GetArray("FRE").GetValue(0)
checks.expect(0.5 < fre < 1.2, "FRE %.3f mm is about sqrt(1 - 2/N) * 0.87 mm" % fre)

# Bad input.
cases = [
    (dict(Input=point_set(moving[:2], labels[:2]), Fixed=point_set(fixed[:2], labels[:2])), "too few"),
    (dict(Input=point_set(moving, labels), Fixed=point_set(fixed, ["X%d" % i for i in range(12)])), "no label is in both"),
    (dict(Input=point_set(moving), Fixed=point_set(fixed, labels)), '"Label"'),
    (dict(Input=point_set(moving, labels[:11] + ["F00"]), Fixed=point_set(fixed, labels)), "twice"),
    (dict(Input=point_set([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], labels[:4]),
          Fixed=point_set([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], labels[:4])), "collinear"),
    (dict(Input=point_set(moving[:3], labels[:3]), Fixed=point_set(fixed[:3], labels[:3]), Model="Affine"), "at least 4"),
]
for props, expected in cases:
    def run():
        f = LandmarkRegistration(**props)
        f.UpdatePipeline()
    text = captured_messages(run)
    checks.expect(expected in text, "error names %r; got %r" % (expected, text[:200]))

checks.finish()
