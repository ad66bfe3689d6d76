"""The DICOM Archive source refuses every bad setting before it talks to a server, with a message
that names the property and the fix, an empty output and no crash; an address where nothing
listens is reported as unreachable within the timeout."""
import shutil
import socket
import tempfile
import threading
import time

from af_orthanc import free_port
from af_test_support import Checks, captured_messages, load_plugin, parse_args

from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
cache = tempfile.mkdtemp(prefix="af_archive_bad_")

# Every case is refused before anything is sent; the port is one where nothing listens anyway.
SERVER = dict(Host="127.0.0.1", DICOMPort=free_port())
cases = [
    (dict(Host=""), "no Host; set Host and DICOMPort"),
    (dict(Transport="DICOMweb"), "no DICOMwebURL"),
    (dict(Host="pacs host"), "is not a host name"),
    (dict(DICOMPort=0), "outside 1 to 65535"),
    (dict(DICOMPort=70000), "outside 1 to 65535"),
    (dict(CalledAETitle=""), "CalledAETitle is empty"),
    (dict(CallingAETitle="A" * 17), "longer than 16"),
    (dict(CallingAETitle="BAD\\AE"), "character an AE title may not"),
    (dict(StudyDateFrom="2024-13-01"), "is not a date"),
    (dict(StudyDateTo="31.01.2024"), "YYYYMMDD"),
    (dict(StudyDateFrom="20240201", StudyDateTo="20240101"), "swap the dates"),
    (dict(PatientName="DOE\\SMITH"), "backslash"),
    (dict(PatientID="X" * 65), "longer than 64"),
    (dict(Modality="C*"), "may not hold wildcards"),
    (dict(StudyInstanceUID="1.2.abc"), "is not a UID"),
    (dict(SeriesInstanceUID="../../etc/passwd"), "is not a UID"),
    (dict(Transport="DICOMweb", DICOMwebURL="ftp://127.0.0.1/dicom-web"), "not an http:// or https:// URL"),
    (dict(Timeout=0.0), "Timeout"),
    (dict(Frame=-1), "negative"),
]
for properties, expected in cases:
    made = []

    def update():
        made.append(DICOMArchive(CacheFolder=cache, **dict(SERVER, **properties)))
        made[0].UpdatePipeline()
    messages = captured_messages(update)
    checks.expect("DICOM Archive:" in messages and expected in messages,
                  "%s: the message says %r: %r" % (properties, expected, messages.strip()[:300]))
    output = made[0].GetClientSideObject().GetOutputDataObject(0)
    checks.expect(output.GetNumberOfPoints() == 0, "%s: the output is empty" % properties)
    Delete(made[0])
    made.clear()

# Nothing listens there: reported as unreachable, within the timeout, for both transports.
for properties in (dict(DICOMPort=free_port()),
                   dict(Transport="DICOMweb", DICOMwebURL="http://127.0.0.1:%d/dicom-web" % free_port())):
    made = []

    def update():
        made.append(DICOMArchive(CacheFolder=cache, Timeout=2.0, **dict(SERVER, **properties)))
        made[0].UpdatePipeline()
    t0 = time.time()
    messages = captured_messages(update)
    checks.expect("unreachable" in messages and ("DICOMPort" in messages or "DICOMwebURL" in messages),
                  "%s: unreachable, and what to check: %r" % (properties, messages.strip()[:300]))
    checks.expect(time.time() - t0 < 8.0, "%s: answered in %.1f s" % (properties, time.time() - t0))
    Delete(made[0])
    made.clear()

# A server that accepts the connection and then says nothing: the Timeout ends the wait, and the
# message says so, for both transports.
silent = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
silent.bind(("127.0.0.1", 0))
silent.listen(8)
held = []
threading.Thread(target=lambda: [held.append(silent.accept()) for _ in range(8)], daemon=True).start()
port = silent.getsockname()[1]
for properties in (dict(DICOMPort=port),
                   dict(Transport="DICOMweb", DICOMwebURL="http://127.0.0.1:%d/dicom-web" % port)):
    made = []

    def update():
        made.append(DICOMArchive(CacheFolder=cache, Timeout=1.5, **dict(SERVER, **properties)))
        made[0].UpdatePipeline()
    t0 = time.time()
    messages = captured_messages(update)
    elapsed = time.time() - t0
    checks.expect("Timeout" in messages and "did not answer within" in messages,
                  "%s: a silent server is reported with the Timeout: %r" % (properties, messages.strip()[:300]))
    checks.expect(elapsed < 15.0, "%s: given up after %.1f s" % (properties, elapsed))
    Delete(made[0])
    made.clear()
silent.close()
shutil.rmtree(cache, ignore_errors=True)

checks.finish()
