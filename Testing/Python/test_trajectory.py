"""Trajectory and 3D Cursor on the phantom: the path's clearance from the vessel tree against a
brute-force distance to the true vessel segments (within 0.1 mm), and from the CT's vessel label
volume (within a voxel), the closest points on the path and on the wall, the projections into the
four angiograms against P, the cursor's pixels against the truth's projections (within 0.01 px),
and bad input (no camera, a zero-length path, a target outside the volume)."""
import builtins

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import field_matrix, labelled_point_source

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
VIEWS = ["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"]

phantom = StereotacticPhantom(Modality="CT", DetectorSubsamples=1)
truth = servermanager.Fetch(phantom, idx=5)
column = lambda name: np.array([truth.GetColumnByName(name).GetValue(i) for i in range(truth.GetNumberOfRows())])
kind = [truth.GetColumnByName("Kind").GetValue(i) for i in range(truth.GetNumberOfRows())]
label = [truth.GetColumnByName("Label").GetValue(i) for i in range(truth.GetNumberOfRows())]
start = np.c_[column("FrameX"), column("FrameY"), column("FrameZ")]
end = np.c_[column("FrameEndX"), column("FrameEndY"), column("FrameEndZ")]
r0, r1 = column("Radius"), column("EndRadius")
segments = [i for i, k in enumerate(kind) if k == "VesselSegment"]
joints = [i for i, k in enumerate(kind) if k == "VesselJoint"]
checks.expect(len(segments) > 10, "the truth lists the vessel segments (%d)" % len(segments))


def brute_clearance(entry, target):
    """min over segments of |path - centreline| - radius there, on a 0.005 parameter grid."""
    s = np.linspace(0.0, 1.0, 201)
    path = target + np.outer(s, entry - target)
    best = (np.inf, None, None)
    for i in segments:
        t = np.linspace(0.0, 1.0, 201)
        axis = start[i] + np.outer(t, end[i] - start[i])
        d = np.linalg.norm(path[:, None, :] - axis[None, :, :], axis=2)
        j, k = np.unravel_index(np.argmin(d), d.shape)
        # refine around the grid minimum
        ss = np.clip(s[j] + np.linspace(-0.006, 0.006, 61), 0, 1)
        tt = np.clip(t[k] + np.linspace(-0.006, 0.006, 61), 0, 1)
        p = target + np.outer(ss, entry - target)
        a = start[i] + np.outer(tt, end[i] - start[i])
        dd = np.linalg.norm(p[:, None, :] - a[None, :, :], axis=2)
        jj, kk = np.unravel_index(np.argmin(dd), dd.shape)
        c = dd[jj, kk] - (r0[i] + tt[kk] * (r1[i] - r0[i]))
        if c < best[0]:
            best = (c, p[jj], i)
    return best


def summary(proxy):
    t = servermanager.Fetch(proxy, idx=3)
    return {t.GetColumn(0).GetValue(i): t.GetColumn(1).GetValue(i) for i in range(t.GetNumberOfRows())}


# A target 4 mm beside a vessel segment's middle, an entry 80 mm away.
i = segments[len(segments) // 2]
axis = end[i] - start[i]
middle = 0.5 * (start[i] + end[i])
side = np.cross(axis, [0.3, 0.2, 1.0])
side /= np.linalg.norm(side)
target = middle + (0.5 * (r0[i] + r1[i]) + 4.0) * side
entry = target + 80.0 * (0.6 * side + 0.8 * np.cross(side, axis / np.linalg.norm(axis)))
cameras = [OutputPort(phantom, 1 + v) for v in range(4)]
path = Trajectory(Points=None, Entry=list(entry), Target=list(target), Vessels=OutputPort(phantom, 5),
                  Cameras=cameras, ProbeRadius=1.0)
s = summary(path)
expected, on_path, which = brute_clearance(entry, target)
print("clearance from the true vessel segments: %.4f mm (brute force %.4f, segment %s); length %.2f mm, arc %.2f, ring %.2f"
      % (s["Clearance, path axis to vessel wall (mm)"], expected, label[which], s["Length (mm)"],
         s["Arc angle (deg)"], s["Ring angle (deg)"]))
checks.near(s["Clearance, path axis to vessel wall (mm)"], expected, 0.1, "clearance from the vessel segments")
checks.near(s["Clearance less the probe radius (mm)"], expected - 1.0, 0.1, "clearance less the probe radius")
checks.near(s["Length (mm)"], 80.0, 1e-9, "the path's length")
got_on_path = np.array([s["Closest on path %s (mm)" % a] for a in "XYZ"])
checks.expect(np.linalg.norm(got_on_path - on_path) < 0.5, "the closest point on the path (%.3f mm off)"
              % np.linalg.norm(got_on_path - on_path))
tube = servermanager.Fetch(path, idx=0)
checks.expect(tube.GetNumberOfPoints() > 0 and tube.GetFieldData().GetArray("ArcAngle") is not None,
              "the path is a tube carrying its numbers")
closest = servermanager.Fetch(path, idx=1)
checks.expect(closest.GetNumberOfPoints() == 2 and closest.GetNumberOfLines() == 1, "the closest approach is marked")

# Leksell's arc and ring for an entry above, to the patient's left (+X) and anterior (+Y) of the
# target, in Leksell axes (Z inferior): d = (sin 30, cos 30 sin 20, -cos 30 cos 20) reads, lateral
# right, arc acos(-dx) = 120 and ring atan2(-dz, dy) = 70; lateral left 60 and 110.
d = np.array([np.sin(np.radians(30)), np.cos(np.radians(30)) * np.sin(np.radians(20)),
              -np.cos(np.radians(30)) * np.cos(np.radians(20))])
for mounting, arc, ring in (("Lateral Right", 120.0, 70.0), ("Lateral Left", 60.0, 110.0)):
    leksell = Trajectory(Points=None, Entry=list(np.array([100.0, 100, 100]) + 70 * d), Target=[100.0, 100, 100],
                         ArcMounting=mounting)
    got = summary(leksell)
    checks.near(got["Arc angle (deg)"], arc, 1e-9, "arc angle, %s" % mounting)
    checks.near(got["Ring angle (deg)"], ring, 1e-9, "ring angle, %s" % mounting)
    Delete(leksell)

# The projections: P X for the end points and the closest points.
proj = servermanager.Fetch(path, idx=2)
worst = 0.0
for v in range(4):
    P = field_matrix(servermanager.Fetch(phantom, idx=1 + v).GetFieldData(), "ProjectionMatrix", 3, 4)
    for name, X in (("Entry", entry), ("Target", target), ("On path", got_on_path)):
        h = P @ np.r_[X, 1.0]
        got = np.array([proj.GetColumnByName(name + " u").GetValue(v), proj.GetColumnByName(name + " v").GetValue(v)])
        worst = builtins.max(worst, np.abs(got - h[:2] / h[2]).max())
checks.expect(proj.GetNumberOfRows() == 4 and worst < 1e-6, "the projections are P X in every view (%.2e px)" % worst)

# The same through the CT's vessel labels (TissueLabel 6): the boundary to about a voxel.
ct = FrameLocalization(Input=phantom)  # the CT in frame mm, its TissueLabel array kept
by_volume = Trajectory(Points=None, Entry=list(entry), Target=list(target), Vessels=ct)
by_volume.VesselArray = ["POINTS", "TissueLabel"]
sv = summary(by_volume)
print("clearance from the label volume: %.3f mm (truth %.3f)" % (sv["Clearance, path axis to vessel wall (mm)"], expected))
checks.near(sv["Clearance, path axis to vessel wall (mm)"], expected, 1.0, "clearance from the vessel label volume (1x1x2 mm voxels)")

# The entry and target as labelled points.
labelled = Trajectory(Points=labelled_point_source({"Target": target, "Entry": entry}), Vessels=OutputPort(phantom, 5))
checks.near(summary(labelled)["Clearance, path axis to vessel wall (mm)"], expected, 0.1,
            "entry and target from labelled points")

# 3D Cursor at every vessel joint: its pixels are the truth's projections.
cursor = StereoCursor(Cameras=cameras)
worst = 0.0
for j in joints[:6]:
    cursor.Position = list(start[j])
    t = servermanager.Fetch(cursor, idx=1)
    for v, view in enumerate(VIEWS):
        got = np.array([t.GetColumnByName("u").GetValue(v), t.GetColumnByName("v").GetValue(v)])
        want = np.array([column("u_" + view)[j], column("v_" + view)[j]])
        worst = builtins.max(worst, np.abs(got - want).max())
print("3D cursor at 6 vessel joints: worst %.2e px from the truth's projections" % worst)
checks.expect(worst < 0.01, "the cursor projects where P puts it (%.2e px)" % worst)


def fails_with(what, words, factory, **properties):
    f = factory(**properties)
    text = captured_messages(lambda: f.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (what, words, text[-300:]))
    Delete(f)


fails_with("a cursor without a camera", ["no camera"], StereoCursor, Cameras=[])
fails_with("a zero-length path", ["same point"], Trajectory, Points=None, Entry=[1.0, 2.0, 3.0], Target=[1.0, 2.0, 3.0])
fails_with("a target outside the volume", ["outside the vessel volume"], Trajectory, Points=None,
           Entry=[0.0, 0.0, 900.0], Target=[0.0, 0.0, 600.0], Vessels=ct)
fails_with("a camera without a matrix", ["ProjectionMatrix"], Trajectory, Points=None, Cameras=[ct])
checks.finish()
