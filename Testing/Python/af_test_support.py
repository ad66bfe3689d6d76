"""Shared helpers for AngioFusion's pvpython tests: arguments, plugin loading, checks, error capture,
PNG reading, and the verdict of a test run inside the ParaView GUI."""
import argparse
import os
import sys

# The measurements shared with the demo and the benchmarks live in scripts/.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))

from af_measure import field_matrix as matrix  # noqa: E402  (re-exported for the tests)
from af_measure import labelled_point_source  # noqa: E402,F401  (re-exported for the tests)
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow


def parse_args():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True, help="path of AngioFusion.so")
    parser.add_argument("--output", help="folder for images a test writes")
    return parser.parse_args()


def load_plugin(path, namespace):
    from paraview.simple import LoadPlugin
    LoadPlugin(path, remote=False, ns=namespace)


class Checks:
    """Collects failed expectations so one run reports all of them; exit code 1 if any failed."""

    def __init__(self):
        self.failures = []
        self.count = 0

    def expect(self, condition, message):
        self.count += 1
        if not condition:
            self.failures.append(message)
            print("FAILED:", message)

    def near(self, value, expected, tolerance, message):
        self.expect(abs(value - expected) <= tolerance,
                    "%s: %r differs from %r by more than %g" % (message, value, expected, tolerance))

    def refused(self, read, cases):
        """For each (path, expected text) of `cases`, read(path) -> (proxy, output, messages) reports
        an error that contains the text and gives an empty output; the proxy is deleted."""
        from paraview.simple import Delete
        for path, expected in cases:
            reader, data, messages = read(path)
            name = os.path.basename(path)
            self.expect(expected in messages, "%s: the error says %r; got %r" % (name, expected, messages[:300]))
            self.expect(data.GetNumberOfPoints() == 0, "%s: no output" % name)
            Delete(reader)

    def finish(self):
        # Views still alive when the interpreter exits break the GLX teardown under Xvfb.
        from paraview import simple
        for view in list(simple.GetViews()):
            simple.Delete(view)
        print("%d passed, %d failed" % (self.count - len(self.failures), len(self.failures)))
        sys.exit(1 if self.failures else 0)


def captured_messages(action):
    """Run action() and return what VTK printed meanwhile (errors, warnings, and Python's stdout)."""
    original = vtkOutputWindow.GetInstance()
    original.Register(None)
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)
    try:
        action()
    finally:
        vtkOutputWindow.SetInstance(original)
        original.UnRegister(None)
    return window.GetOutput()


def made_with_messages(create, **properties):
    """(proxy, its output fetched, what VTK printed meanwhile) of create(**properties) updated:
    a reader's output and its errors for one file."""
    from paraview import servermanager
    made = []

    def create_and_update():
        made.append(create(**properties))
        made[0].UpdatePipeline()
    messages = captured_messages(create_and_update)
    return made[0], servermanager.Fetch(made[0]), messages


def output_digest(proxy):
    """Every point array's values and the grid of a source's output, as one hash: equal digests
    are identical outputs."""
    import hashlib
    import numpy as np
    from paraview import servermanager
    from vtkmodules.util.numpy_support import vtk_to_numpy
    data = servermanager.Fetch(proxy)
    h = hashlib.sha256(repr((data.GetDimensions(), data.GetSpacing())).encode())
    for i in range(data.GetPointData().GetNumberOfArrays()):
        array = data.GetPointData().GetArray(i)
        h.update(array.GetName().encode())
        h.update(np.ascontiguousarray(vtk_to_numpy(array)).tobytes())
    return h.hexdigest()


def write_series_and_angiogram(folder, seed, volume_shape, angiogram_shape):
    """A random axial CT series (volume_shape: slices, rows, columns; 2 mm slices, 0.9 x 0.8 mm
    pixels) and a random greyscale PNG angiogram with its sidecar, in `folder`, for File > Open.
    Returns (the series' first file, the PNG's path)."""
    import numpy as np
    from af_dicom_writer import write_series
    from af_image_writer import write_angiogram_png
    rng = np.random.default_rng(seed)
    slices = volume_shape[0]
    series = write_series(os.path.join(folder, "ct"), rng.normal(40.0, 20.0, size=volume_shape), [1, 0, 0],
                          [0, 1, 0], [[0.0, 0.0, 2.0 * k] for k in range(slices)], (0.9, 0.8))
    png = os.path.join(folder, "angio.png")
    write_angiogram_png(png, rng.integers(0, 255, angiogram_shape).astype(np.uint8))
    return series[0], png


def open_as_file_open(files):
    """Open each (name, path) of `files` as the GUI's File > Open does: the reader its reader factory
    chooses, made, initialised and registered under `name` by ParaView's pipeline controller, and
    updated. Returns ({name: the reader's Python proxy}, the controller)."""
    from paraview import servermanager
    factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
    factory.UpdateAvailableReaders()
    controller = servermanager.vtkSMParaViewPipelineControllerWithRendering()
    made = {}
    for name, path in files:
        factory.CanReadFile(path, servermanager.ActiveConnection.Session)
        proxy = servermanager.ProxyManager().NewProxy(factory.GetReaderGroup(), factory.GetReaderName())
        controller.PreInitializeProxy(proxy)
        proxy.GetProperty("FileName").SetElement(0, path)
        controller.PostInitializeProxy(proxy)
        controller.RegisterPipelineProxy(proxy, name)
        made[name] = servermanager._getPyProxy(proxy)
        made[name].UpdatePipeline()
    return made, controller


def undocumented_properties(proxies):
    """The names of the properties a user sees (panel visibility not "never") that have no
    documentation for the GUI, over all `proxies`."""
    undocumented = []
    for proxy in proxies:
        iterator = proxy.NewPropertyIterator()
        iterator.Begin()
        while not iterator.IsAtEnd():
            prop = iterator.GetProperty()
            doc = prop.GetDocumentation()
            if prop.GetPanelVisibility() != "never" and (doc is None or not doc.GetDescription().strip()):
                undocumented.append(iterator.GetKey())
            iterator.Next()
    return undocumented


def read_png(path):
    """A PNG's pixels as uint8 (rows, columns, channels), the first row the image's bottom (as VTK
    reads it; [::-1] gives the rows from the top, as the screen shows them)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)


def end_gui_test(compare, output):
    """Run compare() (a list of (name, ok)) inside the ParaView GUI and leave the GUI with its verdict:
    written to the process's stderr (the GUI's Python prints to its own window) and to
    output/verdict.txt, exit code 1 if a check failed or compare() raised. The GUI would wait for
    its user, so it leaves at once (os._exit)."""
    import traceback
    try:
        checks = compare()
    except Exception:
        traceback.print_exc(file=sys.__stderr__)
        checks = [("the script ran to its end", False)]
    failed = [name for name, ok in checks if not ok]
    verdict = "".join(("ok: " if ok else "FAILED: ") + name + "\n" for name, ok in checks)
    verdict += "%d passed, %d failed\n" % (len(checks) - len(failed), len(failed))
    sys.__stderr__.write(verdict)
    sys.__stderr__.flush()
    with open(os.path.join(output, "verdict.txt"), "w") as f:
        f.write(verdict)
    os._exit(1 if failed else 0)
