"""The end of GUI.MenusBuildTheWorkflowAsPvbatchReplaysIt (test_gui_menus.xml builds the workflow
through the GUI's menus, toolbar, Properties panel and input dialog, and saves the Python trace the
Tools menu recorded). Run in the GUI's Python shell, this script
  - checks that the menus made the eight pipeline objects and that the camera recovered in the GUI
    projects the phantom's pellets where the phantom's own projection matrix puts them;
  - saves the GUI's state (as File > Save State does), a digest of every output port of every
    pipeline object, and a screenshot of every view;
  - replays the trace and reloads the state in fresh pvbatch processes (this script with --replay),
    which save the same digests and screenshots;
  - compares them: the outputs identical, the views within a grey level.
Environment: AF_SOURCE (the source tree), AF_OUTPUT (a folder; the XML's $PARAVIEW_TEST_ROOT),
AF_PLUGIN (the plugin, for pvbatch) and AF_PVBATCH."""
import json
import os
import subprocess
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

output = os.environ["AF_OUTPUT"]
script = os.path.join(os.environ["AF_SOURCE"], "Testing", "Python", "test_gui_menus.py")
sys.path.insert(0, os.path.dirname(script))  # (the GUI's shell runs this file with no __file__)

import af_test_support  # noqa: E402
from af_test_support import end_gui_test  # noqa: E402
from paraview import servermanager  # noqa: E402
from paraview import simple  # noqa: E402
SIZE = [400, 300]
STEPS = ("StereotacticPhantom", "GantryTiltCorrection", "FrameLocalization", "AngiogramFiducialDetection",
         "AngiogramCamera", "PerspectivePyramid", "OverProjection", "AngiogramFusion")


def pipeline():
    """The pipeline objects by their XML name (one of each is expected)."""
    sources = {}
    for (name, _), proxy in sorted(simple.GetSources().items()):
        sources.setdefault(proxy.GetXMLName(), []).append(proxy)
    return sources


def digest_array(array):
    values = vtk_to_numpy(array).astype(np.float64) if array.GetNumberOfTuples() else np.zeros(0)
    entry = {"components": array.GetNumberOfComponents(), "tuples": array.GetNumberOfTuples()}
    finite = values[np.isfinite(values)]
    entry["not_finite"] = int(values.size - finite.size)
    if finite.size:
        entry.update(sum=float(finite.sum()), sum_of_squares=float((finite ** 2).sum()),
                     min=float(finite.min()), max=float(finite.max()))
    if 0 < values.size <= 64:
        entry["values"] = [v if np.isfinite(v) else repr(v) for v in values.ravel().tolist()]
    return entry


def digest(data):
    """What a data object holds, compactly: sizes, and per array its sums and range (whole if small)."""
    entry = {"class": data.GetClassName()}
    if data.IsA("vtkImageData"):
        entry["extent"] = list(data.GetExtent())
        entry["spacing"] = list(data.GetSpacing())
    if data.IsA("vtkDataSet"):
        entry["points"] = data.GetNumberOfPoints()
        attributes = {"point": data.GetPointData(), "cell": data.GetCellData()}
        if data.IsA("vtkPointSet") and data.GetNumberOfPoints():
            entry["coordinates"] = digest_array(data.GetPoints().GetData())
    elif data.IsA("vtkTable"):
        entry["rows"] = data.GetNumberOfRows()
        attributes = {"row": data.GetRowData()}
    else:
        attributes = {}
    attributes["field"] = data.GetFieldData()
    for kind, arrays in attributes.items():
        for a in range(arrays.GetNumberOfArrays()):
            array = arrays.GetAbstractArray(a)
            key = "%s:%s" % (kind, array.GetName())
            if array.IsA("vtkDataArray"):
                entry[key] = digest_array(array)
            elif array.IsA("vtkStringArray"):
                entry[key] = [array.GetValue(i) for i in range(min(array.GetNumberOfValues(), 64))]
    return entry


def save(prefix):
    """Digests of every output port and a screenshot of every view, under names that the GUI, the
    trace and the state share (the XML name and the count of each kind)."""
    digests = {}
    for name, proxies in pipeline().items():
        for number, proxy in enumerate(proxies):
            proxy.UpdatePipeline()
            algorithm = proxy.GetClientSideObject()
            for port in range(algorithm.GetNumberOfOutputPorts()):
                digests["%s%d:%d" % (name, number, port)] = digest(algorithm.GetOutputDataObject(port))
    with open(os.path.join(output, prefix + "_outputs.json"), "w") as f:
        json.dump(digests, f, indent=1, sort_keys=True)
    manager = servermanager.ProxyManager()
    shown = {}
    for (_, _), view in sorted(manager.GetProxiesInGroup("views").items()):
        if view.GetXMLName() not in ("RenderView", "AngiogramView"):
            continue  # a spreadsheet's picture is its fonts
        # A view is known by what it shows (the trace's replay makes an extra, empty view).
        inputs = []
        for representation in view.Representations:
            connection = representation.SMProxy.GetProperty("Input")
            if representation.Visibility and connection and connection.GetNumberOfProxies():
                inputs.append("%s.%d" % (manager.GetProxyName("sources", connection.GetProxy(0)),
                                         connection.GetOutputPortForConnection(0)))
        inputs.sort()
        if not inputs:
            continue
        key = "%s_%s" % (view.GetXMLName(), "+".join(inputs))
        view.OrientationAxesVisibility = 0
        view.ViewSize = SIZE  # the screenshot's own size: no magnified tiles, which differ by view size
        for representation in view.Representations:
            if representation.Visibility and hasattr(representation, "SetScalarBarVisibility"):
                representation.SetScalarBarVisibility(view, False)  # its fonts follow the view's size
        shown[key] = "%s_view%d.png" % (prefix, len(shown))
        simple.SaveScreenshot(os.path.join(output, shown[key]), view, ImageResolution=SIZE)
    with open(os.path.join(output, prefix + "_views.json"), "w") as f:
        json.dump(shown, f, indent=1, sort_keys=True)
    return digests, shown


def read_png(path):
    return af_test_support.read_png(path)[:, :, :3] / 255.0


def differences(a, b, path=""):
    """Where two digests differ (relative 1e-9 on numbers)."""
    if isinstance(a, dict) and isinstance(b, dict):
        found = ["%s%s: only in one" % (path, k) for k in sorted(set(a) ^ set(b))]
        for k in sorted(set(a) & set(b)):
            found += differences(a[k], b[k], "%s%s/" % (path, k))
        return found
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return sum((differences(x, y, "%s%d/" % (path, i)) for i, (x, y) in enumerate(zip(a, b))), [])
    if isinstance(a, float) or isinstance(b, float):
        ok = isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))
        return [] if ok else ["%s %r against %r" % (path, a, b)]
    return [] if a == b else ["%s %r against %r" % (path, a, b)]  # (not finite values: as strings)


if "--replay" in sys.argv:
    # In a fresh pvbatch: the trace the GUI recorded, or the state it saved, then the same digests.
    what = sys.argv[sys.argv.index("--replay") + 1]
    simple.LoadPlugin(os.environ["AF_PLUGIN"], remote=False)  # into paraview.simple, which the trace imports
    simple._DisableFirstRenderCameraReset()
    if what == "trace":
        with open(os.path.join(output, "gui_trace.py")) as f:
            exec(compile(f.read(), "gui_trace.py", "exec"), {"__name__": "__main__"})
    else:
        simple.LoadState(os.path.join(output, "gui_state.pvsm"))
    save(what)
    for view in list(simple.GetViews()):
        simple.Delete(view)  # views alive at exit break the GLX teardown under Xvfb
    sys.exit(0)


def pellets_error(sources):
    """The GUI's recovered camera against the phantom's own P, at the phantom's pellets (px)."""
    phantom = sources["StereotacticPhantom"][0].GetClientSideObject()
    table = phantom.GetOutputDataObject(5)
    kinds = [table.GetColumnByName("Kind").GetValue(r) for r in range(table.GetNumberOfRows())]
    pellets = np.array([[table.GetColumnByName(c).GetValue(r) for c in ("FrameX", "FrameY", "FrameZ")] + [1.0]
                        for r, kind in enumerate(kinds) if kind == "Pellet"])
    truth = vtk_to_numpy(phantom.GetOutputDataObject(1).GetFieldData().GetArray("ProjectionMatrix"))
    column = sources["AngiogramCamera"][0].GetClientSideObject().GetOutputDataObject(0).GetColumnByName(
        "ProjectionMatrix")
    found = np.array([column.GetComponent(0, i) for i in range(12)]).reshape(3, 4)
    project = lambda P: (P @ pellets.T)[:2] / (P @ pellets.T)[2]
    return np.abs(project(found) - project(np.asarray(truth).reshape(3, 4))).max()


def compare():
    checks = []
    sources = pipeline()
    for name in STEPS:
        checks.append(("the menus made one %s (%d)" % (name, len(sources.get(name, []))), len(sources.get(name, [])) == 1))
    if not all(ok for _, ok in checks):
        return checks
    error = pellets_error(sources)
    checks.append(("the camera recovered in the GUI projects the pellets within 0.1 px (%.4f)" % error, error < 0.1))
    gui, views = save("gui")
    simple.SaveState(os.path.join(output, "gui_state.pvsm"))
    fusion = gui["AngiogramFusion0:0"]
    checks.append(("the fusion holds the angiogram's 512 x 512 pixels (%s)" % fusion.get("extent"),
                   fusion.get("extent") == [0, 511, 0, 511, 0, 0]))
    with open(os.path.join(output, "gui_trace.py")) as f:
        trace = f.read()
    for name in STEPS:
        checks.append(("the trace records %s" % name, "%s(" % name in trace))
    for what in ("trace", "state"):
        run = subprocess.run([os.environ.get("AF_PVBATCH", "pvbatch"), script, "--replay", what],
                             capture_output=True, text=True, timeout=300)
        sys.__stderr__.write(run.stdout[-3000:] + run.stderr[-3000:])
        checks.append(("pvbatch replayed the %s" % what, run.returncode == 0))
        path = os.path.join(output, what + "_outputs.json")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            replayed = json.load(f)
        found = differences(gui, replayed)
        sys.__stderr__.write("%s: %d output ports, %d differences%s\n"
                             % (what, len(gui), len(found), "".join("\n  " + d for d in found[:20])))
        checks.append(("the %s's replay gives the GUI's outputs (%d ports, %d differences)"
                       % (what, len(gui), len(found)), not found and len(gui) >= 15))
        with open(os.path.join(output, what + "_views.json")) as f:
            replayed_views = json.load(f)
        for key, png in sorted(views.items()):
            if key not in replayed_views:
                checks.append(("the %s's replay shows %s" % (what, key), False))
                continue
            a, b = read_png(os.path.join(output, png)), read_png(os.path.join(output, replayed_views[key]))
            same = a.shape == b.shape
            d = np.abs(a - b).max(axis=2) if same else np.ones(1)
            rms, worst = np.sqrt((d ** 2).mean()), d.max()
            sys.__stderr__.write("%s, %s: RMS %.5f, worst %.4f\n" % (what, key, rms, worst))
            checks.append(("the %s's %s is the GUI's (RMS %.5f < 0.002, worst %.4f < 0.05)"
                           % (what, key, rms, worst), same and rms < 0.002 and worst < 0.05))
    checks.append(("the GUI shows the workflow in several views (%s)" % sorted(views), len(views) >= 3))
    # What Apply showed: no view mixes a volume in mm with an image in pixels.
    millimetres = {"StereotacticPhantom1.0", "GantryTiltCorrection1.0", "FrameLocalization1.0", "FrameLocalization1.1"}
    for key in views:
        shown = set(key.split("_", 1)[1].split("+"))
        mixed = shown & millimetres and shown - millimetres
        checks.append(("%s does not mix millimetres and pixels" % key, not mixed))
    return checks


end_gui_test(compare, output)
