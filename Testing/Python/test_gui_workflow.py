"""The workflow in the real ParaView GUI against pvbatch: run inside the GUI (paraview --plugins=
AngioFusion --script=this), it builds the phantom's workflow with the GUI's own proxies
(scripts/stereotaxy_workflow.py), shows the phantom's outputs the way the GUI's Apply does
(ShowInPreferredView), saves screenshots of the 3D view and of the first Angiogram View (the
angiogram under its Over Composite), then runs this same script in pvbatch, which saves the same
views, and compares the images pixel by pixel. Environment: AF_PLUGIN (the plugin's path, for
pvbatch), AF_SOURCE (the source tree; the GUI's --script gives no __file__) and AF_OUTPUT (a
folder for the images). Run by pvbatch it only writes its images."""
import os
import subprocess
import sys

import numpy as np

source = os.environ["AF_SOURCE"]
script = os.path.join(source, "Testing", "Python", "test_gui_workflow.py")
sys.path.insert(0, os.path.join(source, "scripts"))
sys.path.insert(0, os.path.join(source, "Testing", "Python"))

import af_test_support  # noqa: E402
from af_test_support import end_gui_test  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

BATCH = "--batch" in sys.argv
output = os.environ["AF_OUTPUT"]
os.makedirs(output, exist_ok=True)
if BATCH:
    LoadPlugin(os.environ["AF_PLUGIN"], remote=False, ns=globals())
from stereotaxy_workflow import stereotaxy_workflow  # noqa: E402

SIZE = [400, 400]


def build_and_save(prefix):
    """The workflow on the phantom; the 3D view and the first Angiogram View saved as PNG."""
    phantom = StereotacticPhantom(Modality="CT", GantryTilt=10.0, NumberOfSlices=40, SliceSpacing=3.0,
                                  SliceThickness=3.0, DetectorSubsamples=1)
    colours = GetColorTransferFunction("Intensity")
    colours.ApplyPreset("Black-Body Radiation", True)
    colours.RescaleTransferFunction(-200.0, 2000.0)
    opacity = GetOpacityTransferFunction("Intensity")
    opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
    steps = stereotaxy_workflow(OutputPort(phantom, 0), [OutputPort(phantom, 1)], colours=colours,
                                opacity=opacity, view_size=SIZE)
    # The phantom's volume shown as Apply shows it, in a 3D view of its own.
    render_view = CreateRenderView()
    AssignViewToLayout(render_view)  # the GUI draws only views in a layout
    render_view.ViewSize = SIZE
    controller = servermanager.vtkSMParaViewPipelineControllerWithRendering()
    controller.ShowInPreferredView(phantom.SMProxy, 0, render_view.SMProxy)
    display = GetDisplayProperties(OutputPort(phantom, 0), render_view)
    display.VolumeRenderingMode = "Ray Cast Only"  # the same mapper in both processes
    for view in (render_view, steps["views"][0]):
        view.OrientationAxesVisibility = 0
        view.UseColorPaletteForBackground = 0
        view.Background = [0.1, 0.2, 0.6]
    render_view.CameraPosition = [300.0, -600.0, 200.0]
    render_view.CameraFocalPoint = [0.0, 0.0, 0.0]
    render_view.CameraViewUp = [0.0, 0.0, 1.0]
    angiogram_view = steps["views"][0]
    angiogram_view.CameraParallelProjection = 1
    angiogram_view.CameraPosition = [255.5, 255.5, 1000.0]
    angiogram_view.CameraFocalPoint = [255.5, 255.5, 0.0]
    angiogram_view.CameraViewUp = [0.0, 1.0, 0.0]
    angiogram_view.CameraParallelScale = 256.0
    files = {}
    for name, view in (("volume", render_view), ("angiogram", angiogram_view)):
        Render(view)
        files[name] = os.path.join(output, "%s_%s.png" % (prefix, name))
        SaveScreenshot(files[name], view, ImageResolution=SIZE)
    return files


def read_png(path):
    return af_test_support.read_png(path)[:, :, :3] / 255.0


if BATCH:
    build_and_save("pvbatch")
    # Views still alive when the interpreter exits break the GLX teardown under Xvfb.
    for view in list(GetViews()):
        Delete(view)
    sys.exit(0)


def compare():
    checks = []
    gui = build_and_save("gui")
    batch = subprocess.run([os.environ.get("AF_PVBATCH", "pvbatch"), script, "--batch"],
                           capture_output=True, text=True, timeout=240)
    sys.__stderr__.write(batch.stdout[-2000:] + batch.stderr[-2000:])
    checks.append(("pvbatch ran the same script", batch.returncode == 0))
    for name in ("volume", "angiogram"):
        reference = os.path.join(output, "pvbatch_%s.png" % name)
        if not os.path.exists(reference):
            checks.append(("pvbatch wrote its %s view" % name, False))
            continue
        a, b = read_png(gui[name]), read_png(reference)
        same_size = a.shape == b.shape
        d = np.abs(a - b).max(axis=2) if same_size else np.ones(1)
        rms, worst = np.sqrt((d ** 2).mean()), d.max()
        shows = np.abs(a - np.array([0.1, 0.2, 0.6])).max() > 0.2
        sys.__stderr__.write("%s view, GUI against pvbatch: RMS %.5f, worst pixel %.4f, size %s\n"
                             % (name, rms, worst, a.shape))
        checks.append(("the %s view shows something" % name, shows))
        checks.append(("the %s view in the GUI is pvbatch's (RMS %.5f < 0.002, worst %.4f < 0.05)" % (name, rms, worst),
                       same_size and rms < 0.002 and worst < 0.05))
    return checks


end_gui_test(compare, output)
