"""The DICOM Archive source against a real Orthanc started here (DIMSE, or DICOMweb with
--transport DICOMweb): it finds the series this test uploaded by patient, wildcard, date range,
accession number and modality, retrieves a gantry-tilted CT, an MR and an XA angiogram into its
cache, and gives exactly the voxels, geometry and field data that reading the same files from disk
gives; it reports progress, honours cancel, leaves no half series in the cache when the server
stops mid-transfer or a series fails the reader's checks, and names the fix for a wrong AE title,
an unreachable server and a query that matches nothing."""
import argparse
import atexit
import glob
import os
import shutil
import sys
import tempfile
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_archive_series import write_test_studies
from af_orthanc import Orthanc, free_port
from af_test_support import Checks, captured_messages, load_plugin

from paraview.simple import *

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--transport", choices=("DIMSE", "DICOMweb"), default="DIMSE")
parser.add_argument("--output")
args = parser.parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
web = args.transport == "DICOMweb"
work = tempfile.mkdtemp(prefix="af_archive_")
atexit.register(shutil.rmtree, work, True)  # also when a check raises before the end
started = time.time()

series = write_test_studies(os.path.join(work, "files"))
server = Orthanc(dicomweb=web).start()
for name, entry in series.items():
    for path in entry["paths"] if name != "RLE" else []:  # the RLE angiogram arrives later
        server.upload(path)
print("Orthanc %s up with %d instances after %.1f s" % (
    "with DICOMweb" if web else "(DIMSE)", sum(len(e["paths"]) for e in series.values()), time.time() - started))

QUERY_KEYS = ("PatientID", "PatientName", "StudyDateFrom", "StudyDateTo", "AccessionNumber", "Modality")


def archive(cache, **properties):
    """A DICOM Archive proxy that talks to the test server over this run's transport."""
    settings = dict(Transport=args.transport, CacheFolder=cache, Timeout=10.0)
    if web:
        settings.update(DICOMwebURL=server.dicomweb_url)
    else:
        settings.update(Host="127.0.0.1", DICOMPort=server.dicom_port, CalledAETitle=server.aet,
                        CallingAETitle="ANGIOFUSION")
    settings.update(properties)
    return DICOMArchive(**settings)


def run(proxy, data=True):
    """Update (information only, or data too), refresh the information properties, and return
    what VTK printed."""
    messages = captured_messages(proxy.UpdatePipeline if data else proxy.UpdatePipelineInformation)
    proxy.UpdatePropertyInformation()
    return messages


def found(proxy, **keys):
    """The series UIDs a query finds."""
    for key in QUERY_KEYS:
        proxy.SetPropertyWithName(key, keys.get(key, ""))
    proxy.SeriesInstanceUID = "None"
    messages = run(proxy, data=False)
    return set(list(proxy.GetPropertyValue("SeriesUIDList"))[1:]), messages


def image_of(proxy):
    return proxy.GetClientSideObject().GetOutputDataObject(0)


def same_image(ours, theirs, label):
    """Voxels, geometry and field data are identical."""
    checks.expect(ours is not None and ours.GetNumberOfPoints() > 0, "%s: an image came out" % label)
    if ours is None or ours.GetNumberOfPoints() == 0:
        return
    checks.expect(ours.GetDimensions() == theirs.GetDimensions(), "%s: dimensions %s vs %s" % (
        label, ours.GetDimensions(), theirs.GetDimensions()))
    checks.expect(ours.GetOrigin() == theirs.GetOrigin(), "%s: origin" % label)
    checks.expect(ours.GetSpacing() == theirs.GetSpacing(), "%s: spacing" % label)
    d = lambda im: [im.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)]
    checks.expect(d(ours) == d(theirs), "%s: direction %s vs %s" % (label, d(ours), d(theirs)))
    a = vtk_to_numpy(ours.GetPointData().GetArray("Intensity"))
    b = vtk_to_numpy(theirs.GetPointData().GetArray("Intensity"))
    checks.expect(a.dtype == b.dtype and np.array_equal(a, b), "%s: voxels identical" % label)
    fa, fb = ours.GetFieldData(), theirs.GetFieldData()
    names = lambda fd: sorted(fd.GetAbstractArray(i).GetName() for i in range(fd.GetNumberOfArrays()))
    checks.expect(names(fa) == names(fb), "%s: field data %s vs %s" % (label, names(fa), names(fb)))
    for i in range(fb.GetNumberOfArrays()):
        x, y = fb.GetAbstractArray(i), fa.GetAbstractArray(fb.GetAbstractArray(i).GetName())
        if y is None:
            continue
        same = all(x.GetVariantValue(k) == y.GetVariantValue(k) for k in range(x.GetNumberOfValues()))
        checks.expect(same and x.GetNumberOfValues() == y.GetNumberOfValues(),
                      "%s: field %s" % (label, x.GetName()))


def cache_state(cache, uid):
    """(complete series folders for uid, staging folders left) in a cache."""
    complete = [p for p in glob.glob(os.path.join(cache, "*", uid)) if
                os.path.exists(os.path.join(p, ".angiofusion-series.json"))]
    staging = glob.glob(os.path.join(cache, "*", ".staging-*"))
    return complete, staging


# The server answers, and every uploaded series is listed with its patient and study.
cache = os.path.join(work, "cache")
a = archive(cache)
uids, messages = found(a)
everything_else = {e["uid"] for n, e in series.items() if n != "RLE"}
checks.expect(uids == everything_else, "the first search lists what the server holds")
# A series that arrives later shows after Refresh; the same question is not asked again before.
server.upload(series["RLE"]["paths"][0])
uids, messages = found(a)
checks.expect(uids == everything_else, "the same keys give the answers already had")
a.Refresh = 1
uids, messages = found(a)
status = a.GetPropertyValue("ServerStatus")
checks.expect(("C-ECHO" if not web else "QIDO-RS") in status, "the server status says it answered: %r" % status)
checks.expect(uids == {e["uid"] for e in series.values()}, "an empty query finds all %d series: %s" % (len(series), messages))
patients = list(a.GetPropertyValue("Patients"))
checks.expect(len(patients) == 3 and any("DOE^JOHN" in p for p in patients), "three patients listed: %s" % patients)
studies = list(a.GetPropertyValue("Studies"))
checks.expect(len(studies) == 3 and any(series["CT"]["study"] in s for s in studies), "three studies listed: %s" % studies)
descriptions = list(a.GetPropertyValue("SeriesDescriptions"))
choices = list(a.GetPropertyValue("SeriesChoices"))
checks.expect(any("head CT tilted 15" in d and "(24 images)" in d for d in descriptions),
              "the CT is described with its image count: %s" % descriptions)
checks.expect(choices[0].startswith("None") and all(c.split()[0] in uids for c in choices[1:]),
              "the GUI's list starts with None, then one line per series, its UID first")
# The GUI's combo box shows its property's list domain: it holds those lines.
domain = a.GetProperty("SeriesInstanceUID").SMProperty.GetDomain("list")
listed = [domain.GetString(i) for i in range(domain.GetNumberOfStrings())]
checks.expect(listed == choices, "the Series Instance UID list widget offers the series lines: %s" % listed[:2])

# Matching keys: wildcards, date ranges, accession number, modality.
by = {name: e["uid"] for name, e in series.items()}
for keys, expected in (
        (dict(PatientName="DO*"), {"CT", "XA"}),
        (dict(PatientName="?OE^JANE"), {"MR", "GAP"}),
        (dict(PatientID="AF-DOE-1", Modality="CT"), {"CT"}),
        (dict(Modality="XA"), {"XA", "RLE"}),
        (dict(StudyDateFrom="20240101"), {"CT", "XA"}),
        (dict(StudyDateTo="2023-12-31"), {"MR", "GAP", "BIG", "RLE"}),
        (dict(StudyDateFrom="20230601", StudyDateTo="20230630"), {"MR", "GAP"}),
        (dict(StudyDateFrom="20230101", StudyDateTo="20241231"), {"CT", "XA", "MR", "GAP"}),
        (dict(AccessionNumber="ACC2*"), {"MR", "GAP"}),
        (dict(PatientName="ROE*", Modality="MR"), {"MR"})):
    uids, messages = found(a, **keys)
    checks.expect(uids == {by[n] for n in expected}, "%s finds %s, found %s %s" % (
        keys, sorted(expected), sorted(n for n, u in by.items() if u in uids), messages.strip()[:300]))

# A query matching nothing says so and how to widen it.
uids, messages = found(a, PatientName="NOBODY*")
checks.expect(not uids and "no series on the archive matches" in messages and "widen the query" in messages,
              "a query matching nothing is reported: %r" % messages[:300])
Delete(a)

# Retrieval: the output is what the readers give for the same files on disk.
direct = {}
for name in ("CT", "MR", "XA", "RLE"):
    entry = series[name]
    a = archive(cache)
    progress = []
    a.GetClientSideObject().AddObserver("ProgressEvent", lambda o, e: progress.append(o.GetProgress()))
    a.SeriesInstanceUID = entry["uid"]
    messages = run(a)
    checks.expect("ERROR" not in messages, "%s: retrieved without error: %s" % (name, messages[:400]))
    instances = a.GetPropertyValue("RetrievedInstances")
    checks.expect(instances == len(entry["paths"]), "%s: %d instances arrived" % (name, instances))
    checks.expect(len(progress) >= 2 and max(progress) == 1.0, "%s: progress reported (%d events)" % (name, len(progress)))
    seconds, size = a.GetPropertyValue("RetrievalSeconds"), a.GetPropertyValue("RetrievedBytes")
    print("%s retrieval of %s: %d instances, %.2f MB in %.3f s" % (args.transport, name, instances, size / 1e6, seconds))
    if name in ("XA", "RLE"):
        reader = AngiogramReader(FileName=entry["paths"][0])
    else:
        reader = MedicalVolumeReader(FileName=entry["folder"])
    reader.UpdatePipeline()
    same_image(image_of(a), image_of(reader), "%s over %s" % (name, args.transport))
    if name == "CT":
        tilt = image_of(a).GetFieldData().GetArray("GantryTilt").GetValue(0)
        checks.near(tilt, 15.0, 1e-4, "CT: the tilt comes through")
    complete, staging = cache_state(cache, entry["uid"])
    checks.expect(len(complete) == 1 and not staging, "%s: one complete series in the cache, no staging left" % name)
    folder = a.GetPropertyValue("CachedSeriesFolder")
    checks.expect(folder == complete[0] if complete else False, "%s: the cached folder is reported" % name)
    direct[name] = reader
    Delete(a)

# A second source reads the series from the cache; the server is not asked for it again.
a = archive(cache)
a.SeriesInstanceUID = series["CT"]["uid"]
messages = run(a)
checks.expect(a.GetPropertyValue("RetrievedInstances") == 0, "the CT is read from the cache the second time")
same_image(image_of(a), image_of(direct["CT"]), "CT from the cache")
# The XA frame chooses the angiogram's frame as the Angiogram Reader does.
a.SeriesInstanceUID = series["XA"]["uid"]
a.Frame = 1
direct["XA"].Frame = 1
run(a)
direct["XA"].UpdatePipeline()
same_image(image_of(a), image_of(direct["XA"]), "XA frame 1")
Delete(a)

# The documentation's archive examples run as written against this server (both transports are
# up in the DICOMweb run), with its address for theirs and a throw-away user cache.
if web:
    import re
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    os.environ["XDG_CACHE_HOME"] = os.path.join(work, "user_cache")
    pacs = 'PACS = dict(Host="127.0.0.1", DICOMPort=%d, CalledAETitle="%s", CallingAETitle="ANGIOFUSION")' % (
        server.dicom_port, server.aet)
    ran = 0
    for document in ("Documentation/DICOMArchive.md", "Documentation/UserGuide.md"):
        with open(os.path.join(root, document)) as f:
            blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
        for number, code in enumerate(blocks, start=1):
            if not code.startswith("# needs: a DICOM server"):
                continue
            code = code.replace("build/lib/paraview-5.11/plugins/AngioFusion/AngioFusion.so", args.plugin)
            code = re.sub(r"^PACS = dict\(.*\)$", pacs, code, flags=re.M)
            code = re.sub(r'^WEB = ".*"$', 'WEB = "%s"' % server.dicomweb_url, code, flags=re.M)
            failure = []

            def example():
                try:
                    exec(compile(code, "%s, python block %d" % (document, number), "exec"), {"__name__": "__doc__"})
                except Exception as error:
                    failure.append(repr(error))
            messages = captured_messages(example)
            ran += 1
            checks.expect(not failure and "ERROR" not in messages, "%s, python block %d runs: %s %s" % (
                document, number, failure, messages[:400]))
    checks.expect(ran >= 2, "the archive examples of DICOMArchive.md and UserGuide.md ran (%d)" % ran)
    for proxy in list(GetSources().values()):
        if proxy not in direct.values():
            Delete(proxy)

# A series the reader refuses (a slice missing) is not kept.
a = archive(cache)
a.SeriesInstanceUID = series["GAP"]["uid"]
messages = run(a)
complete, staging = cache_state(cache, series["GAP"]["uid"])
checks.expect("fails the Medical Volume Reader's checks" in messages and "not kept" in messages,
              "a series the reader refuses is reported: %r" % messages[:400])
checks.expect(not complete and not staging, "and leaves nothing in the cache")
checks.expect(image_of(a).GetNumberOfPoints() == 0, "and the output is empty")
Delete(a)

# Cancel: the ParaView abort flag stops the transfer; nothing is kept.
fresh = os.path.join(work, "cache_cancel")
a = archive(fresh)
algorithm = a.GetClientSideObject()
algorithm.AddObserver("ProgressEvent", lambda o, e: o.SetAbortExecute(1) if 0 < o.GetProgress() < 1 else None)
a.SeriesInstanceUID = series["CT"]["uid"]
messages = run(a)
complete, staging = cache_state(fresh, series["CT"]["uid"])
checks.expect("canceled" in messages, "cancel is reported: %r" % messages[:300])
checks.expect(not complete and not staging, "a canceled retrieval leaves nothing in the cache")
checks.expect(0 < a.GetPropertyValue("RetrievedInstances") < 24, "it stopped part way (%d instances)" % a.GetPropertyValue("RetrievedInstances"))
Delete(a)

if not web:
    # Wrong AE titles: the server rejects the association; the message names both titles.
    for keys in (dict(CalledAETitle="NOTTHEPACS"), dict(CallingAETitle="STRANGER")):
        a = archive(cache)
        for key, value in keys.items():
            a.SetPropertyWithName(key, value)
        messages = run(a, data=False)
        checks.expect("rejected the association" in messages and "AETitle" in messages,
                      "%s: the rejection names the AE titles: %r" % (keys, messages[:400]))
        Delete(a)
    wrong = dict(DICOMPort=free_port(), Timeout=3.0)
else:
    # A wrong path under the right server, and no server at all.
    a = archive(cache)
    a.DICOMwebURL = server.url + "/not-dicom-web"
    messages = run(a, data=False)
    checks.expect("HTTP 404" in messages and "DICOMwebURL" in messages, "a wrong DICOMweb path is named: %r" % messages[:300])
    Delete(a)
    wrong = dict(DICOMwebURL="http://127.0.0.1:%d/dicom-web" % free_port(), Timeout=3.0)
unreachable = archive(cache)
t0 = time.time()
for key, value in wrong.items():
    unreachable.SetPropertyWithName(key, value)
messages = run(unreachable, data=False)
checks.expect("unreachable" in messages, "an unreachable server is named: %r" % messages[:300])
checks.expect(time.time() - t0 < 10, "and found within the timeout (%.1f s)" % (time.time() - t0))
Delete(unreachable)

# The time a 512 x 512 CT takes to arrive, beside reading the same files from disk.
a = archive(os.path.join(work, "cache_timing"))
t0 = time.time()
a.SeriesInstanceUID = series["BIG"]["uid"]
messages = run(a)
total = time.time() - t0
reader = MedicalVolumeReader(FileName=series["BIG"]["folder"])
t0 = time.time()
reader.UpdatePipeline()
disk = time.time() - t0
same_image(image_of(a), image_of(reader), "512 x 512 CT over %s" % args.transport)
print("TIMING %s: 512x512x%d CT (%.1f MB): retrieval %.2f s (%.1f MB/s), retrieval + checks + read %.2f s; "
      "reading the same files from disk %.2f s" % (
          args.transport, len(series["BIG"]["paths"]), a.GetPropertyValue("RetrievedBytes") / 1e6,
          a.GetPropertyValue("RetrievalSeconds"),
          a.GetPropertyValue("RetrievedBytes") / 1e6 / max(1e-9, a.GetPropertyValue("RetrievalSeconds")), total, disk))
Delete(a)
Delete(reader)

# The server stops mid-transfer: an error, and no half series in the cache.
fresh = os.path.join(work, "cache_killed")
a = archive(fresh, Timeout=5.0)
a.GetClientSideObject().AddObserver("ProgressEvent", lambda o, e: server.kill() if 0.2 < o.GetProgress() < 1 else None)
t0 = time.time()
a.SeriesInstanceUID = series["BIG"]["uid"]
messages = run(a)
complete, staging = cache_state(fresh, series["BIG"]["uid"])
checks.expect("ERROR" in messages and ("broke off" in messages or "unreachable" in messages or "ended after" in messages),
              "a server stopped mid-transfer is reported: %r" % messages[:400])
checks.expect(not complete and not staging, "and leaves no half series in the cache")
checks.expect(time.time() - t0 < 15, "within the timeout (%.1f s)" % (time.time() - t0))
Delete(a)

server.stop()
for proxy in direct.values():
    Delete(proxy)
shutil.rmtree(work, ignore_errors=True)
print("%s test took %.1f s" % (args.transport, time.time() - started))
checks.finish()
