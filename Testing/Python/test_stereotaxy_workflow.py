"""scripts/stereotaxy_workflow.py, the common workflow in one call, on the phantom (a CT with a
10-degree gantry tilt and the PA stereo pair): no pipeline object reports an error; the frame is
localised (frameFromScanner against the phantom's own, at points across the head); each camera
recovered from the angiogram's pellets projects the pellets where the phantom's analytic
projection matrix puts them; the fusion is the pair side by side; and each Angiogram View shows the
angiogram under its pyramid's Over Composite exactly as the rendering composited over the
angiogram's X Ray grey (computed here in numpy from Over Projection's premultiplied RGBA and the
angiogram's values), at one screen pixel per angiogram pixel, from +z and from -z. Every step is on the GUI's
Stereotaxy toolbar.
"""
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, load_plugin, matrix, parse_args
from af_measure import view_pixels

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from stereotaxy_workflow import stereotaxy_workflow  # noqa: E402

checks = Checks()
errors = []


def record(obj, event):
    errors.append(obj.GetClassName())


phantom = StereotacticPhantom(Modality="CT", GantryTilt=10.0, NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                              DetectorSubsamples=1)
colours = GetColorTransferFunction("Intensity")
colours.ApplyPreset("Black-Body Radiation", True)
colours.RescaleTransferFunction(-200.0, 2000.0)
opacity = GetOpacityTransferFunction("Intensity")
opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
angiograms = [OutputPort(phantom, 1), OutputPort(phantom, 2)]
steps = stereotaxy_workflow(OutputPort(phantom, 0), angiograms, colours=colours, opacity=opacity)
proxies = [steps["tilt"], steps["frame"], steps["fusion"]] + sum((steps[k] for k in ("pellets", "camera", "pyramid",
                                                                                        "rendering")), [])
for proxy in proxies:
    algorithm = proxy.GetClientSideObject()
    algorithm.AddObserver("ErrorEvent", record)
    algorithm.GetExecutive().AddObserver("ErrorEvent", record)
steps["fusion"].UpdatePipeline()
for view in steps["views"]:
    Render(view)
checks.expect(not errors, "no pipeline object reports an error (%s)" % errors)

# The frame: frameFromScanner against the phantom's, at the corners of a 160 mm cube on the head.
truth = matrix(servermanager.Fetch(phantom, idx=0).GetFieldData(), "FrameFromScanner", 4, 4)
found = matrix(servermanager.Fetch(steps["frame"]).GetFieldData(), "FrameFromScanner", 4, 4)
corners = np.array([[x, y, z, 1.0] for x in (-80, 80) for y in (-80, 80) for z in (-60, 60)])
worst = np.abs((found - truth) @ corners.T)[:3].max()
print("frame localisation after tilt correction: worst of 8 corners %.3f mm" % worst)
checks.expect(worst < 0.5, "the frame is localised within 0.5 mm over the head (%.3f mm)" % worst)

# The cameras: the pellets where the phantom's own P puts them.
table = servermanager.Fetch(phantom, idx=5)
kinds = [table.GetColumnByName("Kind").GetValue(r) for r in range(table.GetNumberOfRows())]
pellets = np.array([[table.GetColumnByName(c).GetValue(r) for c in ("FrameX", "FrameY", "FrameZ")] + [1.0]
                    for r, kind in enumerate(kinds) if kind == "Pellet"])
for number, (angiogram, camera) in enumerate(zip(angiograms, steps["camera"])):
    P_true = matrix(servermanager.Fetch(phantom, idx=1 + number).GetFieldData(), "ProjectionMatrix", 3, 4)
    column = servermanager.Fetch(camera).GetColumnByName("ProjectionMatrix")
    P_found = np.array([column.GetComponent(0, i) for i in range(12)]).reshape(3, 4)
    project = lambda P: (P @ pellets.T)[:2] / (P @ pellets.T)[2]
    error = np.abs(project(P_found) - project(P_true)).max()
    print("view %d: recovered camera vs the phantom's P at %d pellets: worst %.4f px" % (number, len(pellets), error))
    checks.expect(error < 0.1, "view %d: the recovered camera projects the pellets within 0.1 px (%.4f)" % (number, error))

# The fusion: the stereo pair side by side.
extent = steps["fusion"].GetDataInformation().GetExtent()
checks.expect(extent[1] - extent[0] + 1 == 1024 and extent[3] - extent[2] + 1 == 512,
              "the fused pair is 1024 x 512 (extent %s)" % (extent,))

# The first Angiogram View: the rendering over the angiogram's X Ray grey, pixel for pixel.
view = steps["views"][0]
view.ViewSize = [512, 512]
view.OrientationAxesVisibility = 0
view.CameraParallelProjection = 1
view.CameraPosition = [255.5, 255.5, 1000.0]
view.CameraFocalPoint = [255.5, 255.5, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelScale = 256.0
Render(view)
shown = view_pixels(view)[:, :, :3] / 255.0  # rows = v (this camera has +v up)
image = servermanager.Fetch(phantom, idx=1)
values = vtk_to_numpy(image.GetPointData().GetArray("Unsubtracted")).reshape(512, 512)
lut = GetDisplayProperties(angiograms[0], view).LookupTable
points = np.array(lut.RGBPoints).reshape(-1, 4)
grey = np.interp(values, points[:, 0], points[:, 1])  # the X Ray preset: R = G = B
rendering = servermanager.Fetch(steps["rendering"][0])
e = rendering.GetExtent()
rgba = vtk_to_numpy(rendering.GetPointData().GetArray("Rendering")).reshape(e[3] - e[2] + 1, e[1] - e[0] + 1, 4)
expected = np.repeat(grey[:, :, None], 3, axis=2)
block = (slice(e[2], e[3] + 1), slice(e[0], e[1] + 1))
expected[block] = rgba[..., :3] + (1.0 - rgba[..., 3:4]) * expected[block]
inner = (slice(e[2] + 2, e[3] - 1), slice(e[0] + 2, e[1] - 1))
difference = np.abs(shown[inner] - expected[inner]).max(axis=2)
print("Angiogram View vs the rendering over the angiogram: median %.4f, 99th percentile %.4f, largest %.4f"
      % (np.median(difference), np.percentile(difference, 99), difference.max()))
checks.expect(np.percentile(difference, 99) < 4.0 / 255.0 and difference.max() < 0.25,
              "the view shows the Over Composite over the angiogram (99th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 99), difference.max()))

# Seen from -z with v down (the GUI's "+Z" view direction turned by 180 degrees: the first stored row
# at the top, as a DICOM viewer shows it), the
# composite is still drawn in front of the angiogram: the same picture, upside down.
view.CameraPosition = [255.5, 255.5, -1000.0]
view.CameraViewUp = [0.0, -1.0, 0.0]
Render(view)
below = view_pixels(view)[::-1, :, :3] / 255.0  # rows = v again
difference = np.abs(below[inner] - expected[inner]).max(axis=2)
print("Angiogram View from -z vs the rendering over the angiogram: 99th percentile %.4f, largest %.4f"
      % (np.percentile(difference, 99), difference.max()))
checks.expect(np.percentile(difference, 99) < 4.0 / 255.0 and difference.max() < 0.25,
              "from -z the view shows the Over Composite over the angiogram too (99th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 99), difference.max()))

# The GUI's Stereotaxy toolbar: ParaView 5.11 makes one for a filters category when a proxy of it
# asks (ShowInMenu show_in_toolbar="1", pqProxyGroupMenuManager); every step of the workflow asks.
for name in ("GantryTiltCorrection", "FrameLocalization", "AngiogramFiducialDetection", "AngiogramCamera",
             "PerspectivePyramid", "OverProjection", "AngiogramFusion"):
    hints = servermanager.ProxyManager().GetPrototypeProxy("filters", name).GetHints()
    menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
    checks.expect(menu is not None and menu.GetAttribute("category") == "Stereotaxy"
                  and menu.GetAttribute("show_in_toolbar") == "1", "%s is on the Stereotaxy toolbar" % name)
checks.finish()
