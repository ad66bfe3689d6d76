"""Python traces of the readers File > Open makes replay in a fresh process with identical outputs:
the reader factory's proxies (AFMedicalVolumeReader for a CT series file, AFAngiogramReader for a
greyscale PNG with its sidecar) made and registered inside a trace the way the GUI makes them
(vtkSMParaViewPipelineController), the angiogram shown as Apply shows it; the trace, replayed by
pvpython with the plugin loaded, makes readers of the same label (Python's reader functions make
the File > Open proxies) whose every output array equals the original's.

Run as: test_reader_trace_round_trip.py --plugin P (it runs the trace itself in a fresh pvpython)."""
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_dicom_writer import write_series
from af_image_writer import write_angiogram_png
from af_test_support import Checks, load_plugin, parse_args

from paraview import servermanager, smtrace
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

DIGEST = '''
import hashlib
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from paraview import servermanager


def digest(proxy):
    data = servermanager.Fetch(proxy)
    h = hashlib.sha256(repr((data.GetDimensions(), data.GetSpacing())).encode())
    for i in range(data.GetPointData().GetNumberOfArrays()):
        array = data.GetPointData().GetArray(i)
        h.update(array.GetName().encode())
        h.update(np.ascontiguousarray(vtk_to_numpy(array)).tobytes())
    return h.hexdigest()
'''
exec(DIGEST)

work = tempfile.mkdtemp(prefix="af_trace_")
rng = np.random.default_rng(8)
series = write_series(os.path.join(work, "ct"), rng.normal(40.0, 20.0, size=(5, 18, 14)), [1, 0, 0], [0, 1, 0],
                      [[0.0, 0.0, 2.0 * k] for k in range(5)], (0.9, 0.8))
png = os.path.join(work, "angio.png")
write_angiogram_png(png, rng.integers(0, 255, (24, 32)).astype(np.uint8))

factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
factory.UpdateAvailableReaders()
controller = servermanager.vtkSMParaViewPipelineControllerWithRendering()
render_view = CreateRenderView()
smtrace.start_trace()
made = {}
for name, path in (("ct", series[0]), ("angiogram", png)):
    factory.CanReadFile(path, servermanager.ActiveConnection.Session)
    proxy = servermanager.ProxyManager().NewProxy(factory.GetReaderGroup(), factory.GetReaderName())
    controller.PreInitializeProxy(proxy)
    proxy.GetProperty("FileName").SetElement(0, path)
    controller.PostInitializeProxy(proxy)
    controller.RegisterPipelineProxy(proxy, name)
    made[name] = servermanager._getPyProxy(proxy)
    made[name].UpdatePipeline()
controller.ShowInPreferredView(made["angiogram"].SMProxy, 0, render_view.SMProxy)
trace = smtrace.stop_trace()
expected = {name: [proxy.GetXMLName(), proxy.GetXMLLabel(), digest(proxy)] for name, proxy in made.items()}
print("made:", expected)
print("trace:\n" + trace)
checks.expect("MedicalVolumeReader(" in trace and "AngiogramReader(" in trace,
              "the trace names the readers by their Python names")

replay = os.path.join(work, "replay.py")
with open(replay, "w") as f:
    f.write("from paraview.simple import *\n")
    f.write("LoadPlugin(%r, remote=False, ns=globals())\n" % args.plugin)
    f.write(trace + "\n")
    f.write(DIGEST)
    f.write("import json\nreport = {}\n")
    f.write("for (name, _), proxy in GetSources().items():\n"
            "    report[name] = [proxy.GetXMLName(), proxy.GetXMLLabel(), digest(proxy)]\n")
    f.write("print('REPORT ' + json.dumps(report), flush=True)\n")
    f.write("for view in list(GetViews()):\n    Delete(view)\n")
run = subprocess.run([shutil.which("pvpython") or "pvpython", replay], capture_output=True, text=True, timeout=240)
line = [l for l in run.stdout.splitlines() if l.startswith("REPORT ")]
checks.expect(run.returncode == 0 and line, "the trace replays in a fresh pvpython (%s)" % run.stderr[-400:])
if line:
    report = json.loads(line[0][len("REPORT "):])
    print("replayed:", report)
    for name in ("ct", "angiogram"):
        got = report.get(name)
        checks.expect(got is not None and got[1] == expected[name][1] and got[2] == expected[name][2],
                      "%s: the replayed reader (%s) gives identical outputs" % (name, got[0] if got else None))
shutil.rmtree(work, ignore_errors=True)
checks.finish()
