"""Angiogram Fusion on the phantom, the whole chain as a user runs it: pellets detected, cameras
recovered, the CT localised and warped into each recovered camera's pyramid, rendered and fused.
Every pellet and every vessel joint, projected by the recovered camera (where the fused rendering
puts it), lands within 0.25 px of where the angiogram shows it. End to end: small markers written
into the raw CT at the joints' scanner positions, carried through the frame localisation, warped
and rendered through the recovered cameras, appear in the fused image within 0.25 px of the
angiogram's joints. The fused stereo layouts have the right shape and channels; bad input is
refused with a message."""
import builtins

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import field_matrix, points_by_label

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
VIEWS = ["PA_Left", "PA_Right"]

phantom = StereotacticPhantom(Modality="CT", AngiogramNoise=0.02, StereoAngle=7.0)
truth = servermanager.Fetch(phantom, idx=5)
column = truth.GetColumnByName
joints = {column("Label").GetValue(r): np.array([column(c).GetValue(r) for c in ("FrameX", "FrameY", "FrameZ")])
          for r in range(truth.GetNumberOfRows()) if column("Kind").GetValue(r) == "VesselJoint"}


# Markers in the raw CT: Gaussian blobs (sigma 1.5 mm, well sampled by the 2 mm slices) at the
# joints' scanner positions, in an array of their own, so the frame localisation (from the rods in
# "Intensity") carries them.
scanner_from_frame = field_matrix(servermanager.Fetch(phantom).GetFieldData(), "ScannerFromFrame", 4, 4)
scanner_joints = [list((scanner_from_frame @ np.r_[X, 1.0])[:3]) for X in joints.values()]
marked = ProgrammableFilter(Input=phantom, OutputDataSetType="vtkImageData", Script="""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
out = self.GetOutput(); out.ShallowCopy(self.GetInput())
nx, ny, nz = out.GetDimensions()
origin, spacing = np.array(out.GetOrigin()), np.array(out.GetSpacing())
D = np.array([[out.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
kk, jj, ii = np.mgrid[0:nz, 0:ny, 0:nx]
marks = np.zeros((nz, ny, nx), dtype=np.float64)
for X in %r:
    index = np.linalg.solve(D, np.array(X) - origin) / spacing
    lo = np.maximum(np.floor(index - 6.0 / spacing).astype(int), 0)
    hi = np.minimum(np.ceil(index + 6.0 / spacing).astype(int) + 1, [nx, ny, nz])
    box = (slice(lo[2], hi[2]), slice(lo[1], hi[1]), slice(lo[0], hi[0]))
    P = np.stack([ii[box], jj[box], kk[box]], -1) * spacing
    d = (P - index * spacing) @ D.T
    marks[box] += np.exp(-0.5 * (d ** 2).sum(-1) / 1.5 ** 2)
a = numpy_to_vtk(marks.astype(np.float32).ravel(), deep=1); a.SetName("JointMarkers")
out.GetPointData().AddArray(a)""" % scanner_joints)
localized = FrameLocalization(Input=marked)

renderings, angiograms = [], []
for port, name in enumerate(VIEWS, start=1):
    angiogram = OutputPort(phantom, port)
    detection = AngiogramFiducialDetection(Input=angiogram)
    camera = AngiogramCamera(Input=OutputPort(detection, 2), Markers=OutputPort(detection, 1), Angiogram=angiogram)
    table = servermanager.Fetch(camera)
    P_hat = np.array([table.GetColumnByName("ProjectionMatrix").GetComponent(0, c) for c in range(12)]).reshape(3, 4)
    # Pellets: the recovered camera against the pellets found in the angiogram.
    pellets = servermanager.Fetch(detection, idx=2)
    pixels = servermanager.Fetch(detection, idx=1)
    worst_pellet = 0.0
    for i in range(pellets.GetNumberOfPoints()):
        h = P_hat @ np.r_[pellets.GetPoint(i), 1.0]
        worst_pellet = builtins.max(worst_pellet, np.hypot(h[0] / h[2] - pixels.GetPoint(i)[0], h[1] / h[2] - pixels.GetPoint(i)[1]))
    print("%s: %d pellets, largest |P_hat X - pellet| %.3f px" % (name, pellets.GetNumberOfPoints(), worst_pellet))
    checks.expect(pellets.GetNumberOfPoints() == 8 and worst_pellet < 0.25,
                  "%s: every pellet projected by the recovered camera within 0.25 px (%.3f)" % (name, worst_pellet))

    # Every pellet and vessel joint: where the recovered camera (the fused rendering) puts it,
    # against where the angiogram shows it (the true projection).
    P_true = field_matrix(servermanager.Fetch(phantom, idx=port).GetFieldData(), "ProjectionMatrix", 3, 4)
    project = lambda M, X: (lambda h: h[:2] / h[2])(M @ np.r_[X, 1.0])
    model = points_by_label(pellets)
    offsets = [np.linalg.norm(project(P_hat, X) - project(P_true, X)) for X in list(joints.values()) + list(model.values())]
    print("%s: %d joints and pellets, largest |P_hat X - P X| %.3f px" % (name, len(offsets), builtins.max(offsets)))
    checks.expect(builtins.max(offsets) < 0.25, "%s: every joint and pellet lands within 0.25 px of the angiogram's (%.3f)"
                  % (name, builtins.max(offsets)))

    # The markers in the fused rendering against the angiogram's joints (the true projections).
    pyramid = PerspectivePyramid(Input=localized, Camera=camera, Interpolation="Cubic B-Spline", FillWithMinimum=0,
                                 Scalars=["POINTS", "JointMarkers"])
    rendering = OverProjection(Input=pyramid, Mode="Additive")
    renderings.append(OverProjection(Input=PerspectivePyramid(Input=localized, Camera=camera), Mode="Additive",
                                     AdditiveOffset=1000.0))
    angiograms.append(angiogram)
    r = servermanager.Fetch(rendering)
    e = r.GetExtent()
    rendered = np.zeros((512, 512))
    rendered[e[2]:e[3] + 1, e[0]:e[1] + 1] = vtk_to_numpy(r.GetPointData().GetArray("Rendering")).reshape(
        e[3] - e[2] + 1, e[1] - e[0] + 1)
    gaps = []
    for X in joints.values():
        u, v = project(P_true, X)
        # Markers of sigma 5 px in the image, left out where another joint projects within 18 px.
        others = [np.linalg.norm(project(P_true, Y) - (u, v)) for Y in joints.values()]
        if sorted(others)[1] < 18.0:
            continue
        i, j = int(round(u)), int(round(v))
        window = rendered[j - 9:j + 10, i - 9:i + 10]
        vv, uu = np.mgrid[j - 9:j + 10, i - 9:i + 10]
        gaps.append(np.hypot((window * uu).sum() / window.sum() - u, (window * vv).sum() / window.sum() - v))
    print("%s: %d isolated joint markers in the fused rendering, largest distance to the angiogram's joint %.3f px"
          % (name, len(gaps), builtins.max(gaps)))
    checks.expect(len(gaps) >= 8 and builtins.max(gaps) < 0.25,
                  "%s: the CT's markers land on the angiogram's joints within 0.25 px (%d, %.3f)"
                  % (name, len(gaps), builtins.max(gaps)))

# The fused images: one view blended, the pair side by side, cross-eyed and as an anaglyph.
fused = AngiogramFusion(Input=[angiograms[0]], Rendering=[renderings[0]], FusionMode="Vessels In Colour")
one = servermanager.Fetch(fused)
checks.expect(one.GetDimensions() == (512, 512, 1) and one.GetPointData().GetScalars().GetNumberOfComponents() == 3,
              "one fused view: the angiogram's grid, RGB")
for layout, width in (("Side By Side", 1024), ("Cross-Eyed", 1024), ("Anaglyph", 512)):
    pair = AngiogramFusion(Input=angiograms, Rendering=renderings, StereoMode=layout)
    image = servermanager.Fetch(pair)
    rgb = vtk_to_numpy(image.GetPointData().GetArray("Fused")).reshape(512, width, 3)
    checks.expect(image.GetDimensions()[:2] == (width, 512), "%s: %d x 512" % (layout, width))
    if layout == "Anaglyph":
        checks.expect(np.allclose(rgb[..., 1], rgb[..., 2]) and not np.allclose(rgb[..., 0], rgb[..., 1]),
                      "anaglyph: red from the left view, cyan from the right")
    else:
        left, right = rgb[:, :512], rgb[:, 512:]
        checks.expect(not np.allclose(left, right), "%s: two different views" % layout)
    Delete(pair)


def fails_with(what, words, **properties):
    f = AngiogramFusion(**properties)
    text = captured_messages(lambda: f.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (what, words, text[-300:]))
    Delete(f)


fails_with("a stereo mode with one view", ["two"], Input=[angiograms[0]], Rendering=[renderings[0]], StereoMode="Anaglyph")
fails_with("an angiogram without its rendering", ["rendering"], Input=angiograms, Rendering=[renderings[0]])
big = OverProjection(Input=PerspectivePyramid(Input=localized, Camera=angiograms[0], ImageSize=[1024, 1024]), Mode="Additive")
fails_with("a rendering larger than its angiogram", ["does not fit"], Input=[angiograms[0]], Rendering=[big])
checks.finish()
