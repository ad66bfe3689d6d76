"""State files keep the readers and the Angiogram View: a state saved with the readers File > Open
makes (AFMedicalVolumeReader, AFAngiogramReader) and an angiogram shown the way Apply shows it (in
an Angiogram View) loads in a fresh process with the same proxies, the same view type and
identical outputs (every array's values); and a state of an earlier version, whose readers were
named MedicalVolumeReader and AngiogramReader, loads with identical outputs too.

Run as: test_reader_state_round_trip.py --plugin P (it runs itself again, as a fresh process, to
load each state)."""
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
from af_test_support import Checks, load_plugin

from paraview import servermanager
from paraview.simple import *

plugin = sys.argv[sys.argv.index("--plugin") + 1]
load_plugin(plugin, globals())


def digest(proxy):
    """Every point array's values and the grid of a source's output, as one hash."""
    data = servermanager.Fetch(proxy)
    h = hashlib.sha256(repr((data.GetDimensions(), data.GetSpacing())).encode())
    for i in range(data.GetPointData().GetNumberOfArrays()):
        array = data.GetPointData().GetArray(i)
        h.update(array.GetName().encode())
        h.update(np.ascontiguousarray(vtk_to_numpy(array)).tobytes())
    return h.hexdigest()


if "--load" in sys.argv:
    # The fresh process: load the state, report what it holds.
    state = sys.argv[sys.argv.index("--load") + 1]
    LoadState(state)
    report = {"sources": {}, "views": sorted(v.GetXMLName() for v in GetViews())}
    for (name, _), proxy in GetSources().items():
        report["sources"][name] = [proxy.GetXMLName(), digest(proxy)]
    print("REPORT " + json.dumps(report), flush=True)
    for view in list(GetViews()):
        Delete(view)
    sys.exit(0)

checks = Checks()
work = tempfile.mkdtemp(prefix="af_state_")
rng = np.random.default_rng(4)
series = write_series(os.path.join(work, "ct"), rng.normal(40.0, 20.0, size=(6, 20, 16)), [1, 0, 0], [0, 1, 0],
                      [[0.0, 0.0, 2.0 * k] for k in range(6)], (0.9, 0.8))
png = os.path.join(work, "angio.png")
write_angiogram_png(png, rng.integers(0, 255, (30, 40)).astype(np.uint8))

# The readers File > Open makes (its reader factory's choice), registered as the GUI registers them.
factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
factory.UpdateAvailableReaders()
controller = servermanager.vtkSMParaViewPipelineControllerWithRendering()
made = {}
for name, path, prop in (("ct", series[0], "FileName"), ("angiogram", png, "FileName")):
    factory.CanReadFile(path, servermanager.ActiveConnection.Session)
    proxy = servermanager.ProxyManager().NewProxy(factory.GetReaderGroup(), factory.GetReaderName())
    controller.PreInitializeProxy(proxy)
    proxy.GetProperty(prop).SetElement(0, path)
    controller.PostInitializeProxy(proxy)
    controller.RegisterPipelineProxy(proxy, name)
    made[name] = servermanager._getPyProxy(proxy)
    made[name].UpdatePipeline()
render_view = CreateRenderView()
shown = controller.ShowInPreferredView(made["angiogram"].SMProxy, 0, render_view.SMProxy)
expected = {name: [proxy.GetXMLName(), digest(proxy)] for name, proxy in made.items()}
print("saved:", expected)
checks.expect(expected["ct"][0] == "AFMedicalVolumeReader" and expected["angiogram"][0] == "AFAngiogramReader",
              "File > Open's readers are the AF proxies (%s)" % {k: v[0] for k, v in expected.items()})
checks.expect(shown is not None and shown.GetXMLName() == "AngiogramView", "the angiogram is in an Angiogram View")
state = os.path.join(work, "session.pvsm")
SaveState(state)

# An earlier version's state: the same file with the readers' old names.
with open(state) as f:
    text = f.read()
old_state = os.path.join(work, "earlier.pvsm")
with open(old_state, "w") as f:
    f.write(text.replace('type="AFMedicalVolumeReader"', 'type="MedicalVolumeReader"')
            .replace('type="AFAngiogramReader"', 'type="AngiogramReader"'))
checks.expect('type="AFMedicalVolumeReader"' in text, "the state names the File > Open reader")

for label, path, names in (("this version's state", state, ("AFMedicalVolumeReader", "AFAngiogramReader")),
                           ("an earlier version's state", old_state, ("MedicalVolumeReader", "AngiogramReader"))):
    run = subprocess.run([shutil.which("pvpython") or "pvpython", os.path.abspath(__file__), "--plugin", plugin, "--load", path],
                         capture_output=True, text=True, timeout=240)
    line = [l for l in run.stdout.splitlines() if l.startswith("REPORT ")]
    checks.expect(run.returncode == 0 and line, "%s loads in a fresh process (%s)" % (label, run.stderr[-300:]))
    if not line:
        continue
    report = json.loads(line[0][len("REPORT "):])
    print(label, report)
    checks.expect([report["sources"].get(n, [None])[0] for n in ("ct", "angiogram")] == list(names),
                  "%s: the readers come back as %s" % (label, names))
    checks.expect(all(report["sources"].get(n, [None, None])[1] == expected[n][1] for n in ("ct", "angiogram")),
                  "%s: the outputs are identical" % label)
    checks.expect("AngiogramView" in report["views"], "%s: the Angiogram View comes back (%s)" % (label, report["views"]))
shutil.rmtree(work, ignore_errors=True)
checks.finish()
