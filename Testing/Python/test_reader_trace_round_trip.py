"""Python traces of the readers File > Open makes replay in a fresh process with identical outputs:
the reader factory's proxies (AFMedicalVolumeReader for a CT series file, AFAngiogramReader for a
greyscale PNG with its sidecar) made and registered inside a trace the way the GUI makes them
(vtkSMParaViewPipelineController), the angiogram shown as Apply shows it; the trace, replayed by
pvpython with the plugin loaded, makes readers of the same label (Python's reader functions make
the File > Open proxies) whose every output array equals the original's.

Run as: test_reader_trace_round_trip.py --plugin P (it runs the trace itself in a fresh pvpython)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile


from af_test_support import (Checks, load_plugin, open_as_file_open, output_digest, parse_args,
                             write_series_and_angiogram)

from paraview import servermanager, smtrace
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

digest = output_digest

work = tempfile.mkdtemp(prefix="af_trace_")
ct, png = write_series_and_angiogram(work, 8, (5, 18, 14), (24, 32))

render_view = CreateRenderView()
smtrace.start_trace()
made, controller = open_as_file_open((("ct", ct), ("angiogram", png)))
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
    f.write("import sys\nsys.path.insert(0, %r)\n" % os.path.dirname(os.path.abspath(__file__)))
    f.write("from af_test_support import output_digest as digest\n")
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
