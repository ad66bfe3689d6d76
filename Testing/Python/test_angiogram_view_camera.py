"""A ParaView render view put into the Angiogram Camera's view camera (position, focal point, view up,
view angle, window centre) shows a 3D point where the projection matrix puts it: a small sphere's
rendered centroid against P X, for a centred and an off-centre piercing point."""
import numpy as np

from af_test_support import Checks, labelled_point_source, load_plugin, parse_args
from af_measure import field_matrix, pellets_from_truth, view_pixels

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(Modality="CT", SliceDimensions=[64, 64], NumberOfSlices=8)
pellets = {k: v for k, v in pellets_from_truth(servermanager.Fetch(phantom, idx=5)).items() if k.startswith("PA")}
P0 = field_matrix(servermanager.Fetch(phantom, idx=1).GetFieldData(), "ProjectionMatrix", 3, 4)


def project(P, X):
    h = P @ np.r_[X, 1.0]
    return h[:2] / h[2]


view = CreateView("RenderView")
view.ViewSize = [512, 512]
view.OrientationAxesVisibility = 0
view.Background = [0, 0, 0]
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
targets = [np.array([30.0, -20.0, 40.0]), np.array([-45.0, 10.0, -30.0])]
for X in targets:
    sphere = Sphere(Center=list(X), Radius=1.5, ThetaResolution=32, PhiResolution=32)
    d = Show(sphere, view)
    d.AmbientColor = d.DiffuseColor = [1, 1, 1]
    d.Ambient, d.Diffuse = 1.0, 0.0
Render(view)  # the first render resets the camera; the angiogram's camera comes after it

for name, shift in (("centred piercing point", (0.0, 0.0)), ("piercing point off by (40, -25) px", (40.0, -25.0))):
    P = P0.copy()
    P[0] += shift[0] * P[2]
    P[1] += shift[1] * P[2]
    markers = {k: [*project(P, v), 0.0] for k, v in pellets.items()}
    # Shifting the image is nearly a rotation for markers in a narrow cone, so the piercing point is
    # given (Known Intrinsics) rather than fitted.
    camera = AngiogramCamera(Input=labelled_point_source(pellets), Markers=labelled_point_source(markers), Angiogram=OutputPort(phantom, 1),
                             CameraModel="Known Intrinsics", UsePiercingPoint=1,
                             PiercingPoint=[255.5 + shift[0], 255.5 + shift[1]])
    table = servermanager.Fetch(camera)
    value = lambda n: [table.GetColumnByName(n).GetComponent(0, c) for c in range(table.GetColumnByName(n).GetNumberOfComponents())]
    view.CameraPosition = value("ViewPosition")
    view.CameraFocalPoint = value("ViewFocalPoint")
    view.CameraViewUp = value("ViewUp")
    view.CameraViewAngle = value("ViewAngle")[0]
    view.GetActiveCamera().SetWindowCenter(*value("WindowCenter"))
    Render(view)
    pixels = view_pixels(view)[::-1, :, 0].astype(float)
    for X in targets:
        expected = project(P, X)
        window = pixels[int(expected[1]) - 12:int(expected[1]) + 13, int(expected[0]) - 12:int(expected[0]) + 13]
        ys, xs = np.nonzero(window > 128)
        weights = window[window > 128]
        checks.expect(weights.size > 0, "%s: the sphere is in view near %s" % (name, expected))
        if weights.size:
            found = np.array([(xs * weights).sum(), (ys * weights).sum()]) / weights.sum() + np.floor(expected) - 12
            error = np.linalg.norm(found - expected)
            print("%s: sphere at (%.2f, %.2f), P X at (%.2f, %.2f): %.3f px" % (name, *found, *expected, error))
            checks.expect(error < 0.25, "%s: rendered %.3f px from P X" % (name, error))
    Delete(camera)
checks.finish()
