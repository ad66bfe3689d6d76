"""What a user sees after Apply: each output shown the way the GUI shows it, through ParaView's own
pipeline controller (vtkSMParaViewPipelineControllerWithRendering::ShowInPreferredView, what the
GUI's Apply calls for every output port, with the current render view), and the plugin's display
hints. The phantom's volume is a volume in the 3D view; each of its four angiograms is an image in
a view of its own (an "Angiogram View": a render view in 2D mode without orientation axes),
coloured with ParaView's "X Ray" preset (light where the line integral is low, dark where it is
high); the truth table is not shown (no spreadsheet opens). The Angiogram Reader's image and Over
Projection's rendering go to views of their own too, and Angiogram Fusion's colour image shows in
its own colours (Map Scalars off) in one; the volumes' and the reader's "Intensity" get
ParaView's "Grayscale" preset. The presets are checked against ParaView's own preset definitions.
paraview.simple's Show() into a given view takes the representation hints (not the view hints,
which only the GUI's Apply and ShowInPreferredView follow).
"""
import json
import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_image_writer import write_angiogram_png
from af_test_support import Checks, load_plugin, parse_args
from af_measure import view_pixels  # noqa: E402 (af_test_support puts scripts/ on the path)

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
controller = servermanager.vtkSMParaViewPipelineControllerWithRendering()
pxm = servermanager.ProxyManager()


def views_of_type(name):
    return [v for v in GetViews() if v.GetXMLName() == name]


def has_preset(lut, name):
    """Whether a colour map's points are the preset's, rescaled to the map's range."""
    ours = np.array(lut.RGBPoints).reshape(-1, 4)
    theirs = preset_points(name)
    if ours.shape != theirs.shape:
        return False
    scale = lambda p: (p[:, 0] - p[0, 0]) / (p[-1, 0] - p[0, 0])
    return np.allclose(scale(ours), scale(theirs), atol=1e-6) and np.allclose(ours[:, 1:], theirs[:, 1:], atol=1e-6)


# ParaView's own preset catalogue is the oracle for what "X Ray" and "Grayscale" are.
presets = servermanager.vtkSMTransferFunctionPresets.GetInstance()


def preset_points(name):
    """A preset's colour points (x, r, g, b), from ParaView's catalogue."""
    for index in range(presets.GetNumberOfPresets()):
        if presets.GetPresetName(index) == name:
            return np.array(json.loads(presets.GetPresetAsString(index))["RGBPoints"]).reshape(-1, 4)
    raise KeyError(name)


render_view = CreateRenderView()  # the GUI's first view
phantom = StereotacticPhantom(Modality="CT", SliceDimensions=[128, 128], PixelSpacing=[2.0, 2.0],
                              NumberOfSlices=24, SliceSpacing=5.0, SliceThickness=5.0, DetectorSubsamples=1)
phantom.UpdatePipeline()
shown_in = {}
for port in range(phantom.GetNumberOfOutputPorts()):
    view = controller.ShowInPreferredView(phantom.SMProxy, port, render_view.SMProxy)
    shown_in[port] = view
names = ["Volume", "PA_Left", "PA_Right", "LAT_Left", "LAT_Right", "Truth"]
print({names[p]: (v.GetXMLName() if v else None) for p, v in shown_in.items()})

# The volume: a volume in the 3D view, greyscale.
checks.expect(shown_in[0] is not None and shown_in[0].GetGlobalID() == render_view.SMProxy.GetGlobalID(),
              "the volume is shown in the current 3D view")
volume_display = GetDisplayProperties(OutputPort(phantom, 0), render_view)
checks.expect(volume_display.Representation == "Volume", "the volume as a Volume (got %s)" % volume_display.Representation)
checks.expect(volume_display.ColorArrayName[1] == "Intensity" and has_preset(volume_display.LookupTable, "Grayscale"),
              "the volume coloured by Intensity with the Grayscale preset")

# The angiograms: four views of their own, images, the X Ray preset.
angiogram_views = [shown_in[p] for p in range(1, 5)]
checks.expect(all(v is not None and v.GetXMLName() == "AngiogramView" for v in angiogram_views),
              "each angiogram is shown in an Angiogram View")
checks.expect(len({v.GetGlobalID() for v in angiogram_views if v}) == 4, "four angiograms, four views")
for port, view_proxy in zip(range(1, 5), angiogram_views):
    view = servermanager._getPyProxy(view_proxy)
    display = GetDisplayProperties(OutputPort(phantom, port), view)
    checks.expect(display.Representation == "Slice", "%s: an image (Slice), got %s" % (names[port], display.Representation))
    checks.expect(display.ColorArrayName[1] == "Unsubtracted" and has_preset(display.LookupTable, "X Ray"),
                  "%s: coloured by Unsubtracted with the X Ray preset" % names[port])
    checks.expect(view.InteractionMode == "2D" and view.OrientationAxesVisibility == 0,
                  "%s: its view is in 2D mode without orientation axes" % names[port])
# X Ray: light at the low end (little attenuation), dark at the high end (vessels), per ParaView.
xray = preset_points("X Ray")
checks.expect(xray[0, 1:].min() > 0.9 and xray[-1, 1:].max() < 0.1, "ParaView's X Ray preset runs from white to black")

# The truth table: not shown, no spreadsheet.
checks.expect(shown_in[5] is None and not views_of_type("SpreadSheetView"), "the truth table opens no spreadsheet")

# The Angiogram Reader's image and Over Projection's rendering: views of their own.
work = tempfile.mkdtemp(prefix="af_display_")
png = os.path.join(work, "angio.png")
write_angiogram_png(png, np.random.default_rng(2).integers(0, 255, (48, 64)).astype(np.uint8))
reader = OpenDataFile(png)
reader.UpdatePipeline()
view = controller.ShowInPreferredView(reader.SMProxy, 0, render_view.SMProxy)
checks.expect(view is not None and view.GetXMLName() == "AngiogramView", "the Angiogram Reader's image: an Angiogram View")
if view is not None:
    display = GetDisplayProperties(reader, servermanager._getPyProxy(view))
    checks.expect(display.Representation == "Slice" and display.ColorArrayName[1] == "Intensity"
                  and has_preset(display.LookupTable, "Grayscale"),
                  "the reader's image: Slice, Intensity, Grayscale")
# (A phantom whose localizers Frame Localization finds: 3 mm slices.)
scan = StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0, DetectorSubsamples=1)
ct = FrameLocalization(Input=scan)
pyramid = PerspectivePyramid(Input=ct, Camera=OutputPort(scan, 1), SliceSpacing=4.0)
rendering = OverProjection(Input=pyramid, Mode="Opacity Only")
rendering.UpdatePipeline()
checks.expect(rendering.GetDataInformation().GetNumberOfPoints() > 0, "Over Projection renders the phantom")
view = controller.ShowInPreferredView(rendering.SMProxy, 0, render_view.SMProxy)
checks.expect(view is not None and view.GetXMLName() == "AngiogramView"
              and view.GetGlobalID() not in {v.GetGlobalID() for v in angiogram_views},
              "Over Projection's rendering: an Angiogram View of its own")
# In its own colours: on a black background the screen shows the premultiplied rendering.
view = servermanager._getPyProxy(view)
display = GetDisplayProperties(rendering, view)
checks.expect(display.ColorArrayName[1] == "RenderingRGBA" and display.MapScalars == 0,
              "the rendering's colours are shown as they are (%s, Map Scalars %d)"
              % (display.ColorArrayName[1], display.MapScalars))
view.ViewSize = [512, 512]
view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
Render(view)
view.CameraParallelProjection = 1
view.CameraPosition, view.CameraFocalPoint = [255.5, 255.5, 1000.0], [255.5, 255.5, 0.0]
view.CameraViewUp, view.CameraParallelScale = [0.0, 1.0, 0.0], 256.0
Render(view)
out = servermanager.Fetch(rendering)
e = out.GetExtent()
premultiplied = np.zeros((512, 512, 3))
premultiplied[e[2]:e[3] + 1, e[0]:e[1] + 1] = vtk_to_numpy(out.GetPointData().GetArray("Rendering")).reshape(
    e[3] - e[2] + 1, e[1] - e[0] + 1, 4)[:, :, :3]
difference = np.abs(view_pixels(view)[:, :, :3] / 255.0 - premultiplied)[2:-2, 2:-2].max(axis=2)
print("Over Projection's view against its premultiplied rendering: median %.4f, 99th percentile %.4f"
      % (np.median(difference), np.percentile(difference, 99)))
checks.expect(np.percentile(difference, 99) <= 2.0 / 255.0,
              "the view shows Over Projection's rendering over black as composited (99th percentile %.4f)"
              % np.percentile(difference, 99))

# A volume made while an Angiogram View is the active view (as after Apply on the phantom): a 3D
# view, never over the angiogram's pixels.
for make in (lambda: GantryTiltCorrection(Input=OutputPort(scan, 0)), lambda: ct):
    volume = make()
    volume.UpdatePipeline()
    shown = controller.ShowInPreferredView(volume.SMProxy, 0, angiogram_views[0])
    checks.expect(shown is not None and shown.GetXMLName() == "RenderView",
                  "%s's volume with an Angiogram View active: a render view (%s)"
                  % (volume.GetXMLName(), shown and shown.GetXMLName()))
    in_angiogram_view = servermanager.GetRepresentation(volume, servermanager._getPyProxy(angiogram_views[0]))
    checks.expect(not in_angiogram_view or not in_angiogram_view.Visibility,
                  "%s's volume is not drawn over the angiogram" % volume.GetXMLName())

# Angiogram Fusion's colour image: an Angiogram View of its own, in its own colours (Map Scalars
# off), the screen pixels those of "FusedRGB".
fusion = AngiogramFusion(Input=OutputPort(scan, 1), Rendering=rendering)
fusion.UpdatePipeline()
view = servermanager._getPyProxy(controller.ShowInPreferredView(fusion.SMProxy, 0, render_view.SMProxy))
display = GetDisplayProperties(fusion, view) if view else None
checks.expect(view is not None and view.GetXMLName() == "AngiogramView" and display.Representation == "Slice"
              and display.ColorArrayName[1] == "FusedRGB" and display.MapScalars == 0,
              "the fusion: an Angiogram View, Slice, FusedRGB with Map Scalars off (%s)"
              % (display and (display.Representation, display.ColorArrayName[1], display.MapScalars),))
if view is not None:
    view.ViewSize = [512, 512]
    Render(view)  # the first render resets the camera: place it after
    view.CameraParallelProjection = 1
    view.CameraPosition, view.CameraFocalPoint = [255.5, 255.5, 1000.0], [255.5, 255.5, 0.0]
    view.CameraViewUp, view.CameraParallelScale = [0.0, 1.0, 0.0], 256.0
    Render(view)
    shown = view_pixels(view)[:, :, :3].astype(float)
    colours = vtk_to_numpy(servermanager.Fetch(fusion).GetPointData().GetArray("FusedRGB")).reshape(512, 512, 3)
    inner = (slice(2, -2), slice(2, -2))
    difference = np.abs(shown[inner] - colours[inner]).max(axis=2)
    print("fusion view against FusedRGB: median %g, 99th percentile %g, worst %g of 255"
          % (np.median(difference), np.percentile(difference, 99), difference.max()))
    # (A few pixels at sharp edges take the neighbouring texel.)
    checks.expect(np.percentile(difference, 99) <= 2,
                  "the fusion view shows the fused colours pixel for pixel (99th percentile %g of 255)"
                  % np.percentile(difference, 99))
# The representation's defaults leave every other image mapped through its colour map.
checks.expect(Show(OutputPort(phantom, 1), CreateView("AngiogramView")).MapScalars == 1,
              "an angiogram keeps Map Scalars on")

# paraview.simple's Show into a view: the representation hint (the volume as a Volume).
other = CreateRenderView()
checks.expect(Show(OutputPort(phantom, 0), other).Representation == "Volume",
              "Show() into a render view takes the representation hint")
shutil.rmtree(work, ignore_errors=True)
checks.finish()
