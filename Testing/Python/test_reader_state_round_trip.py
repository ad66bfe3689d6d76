"""State files keep the readers and the Angiogram View: a state saved with the readers File > Open
makes (AFMedicalVolumeReader, AFAngiogramReader) and an angiogram shown the way Apply shows it (in
an Angiogram View) loads in a fresh process with the same proxies, the same view type and
identical outputs (every array's values); and a state of an earlier version, whose readers were
named MedicalVolumeReader and AngiogramReader, loads with identical outputs too.

Run as: test_reader_state_round_trip.py --plugin P (it runs itself again, as a fresh process, to
load each state)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile


from af_test_support import (Checks, load_plugin, open_as_file_open, output_digest,
                             write_series_and_angiogram)

from paraview import servermanager
from paraview.simple import *

plugin = sys.argv[sys.argv.index("--plugin") + 1]
load_plugin(plugin, globals())


digest = output_digest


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
ct, png = write_series_and_angiogram(work, 4, (6, 20, 16), (30, 40))

# The readers File > Open makes (its reader factory's choice), registered as the GUI registers them.
made, controller = open_as_file_open((("ct", ct), ("angiogram", png)))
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
