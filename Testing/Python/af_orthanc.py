"""A throw-away Orthanc for the DICOM Archive tests: free ports on 127.0.0.1, its own configuration,
storage and index in a temporary folder, run as the current user, and always stopped (atexit)."""
import atexit
import ctypes
import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.request

ORTHANC = shutil.which("Orthanc") or "/usr/sbin/Orthanc"
DICOMWEB_PLUGIN_CANDIDATES = ("/usr/share/orthanc/plugins/libOrthancDicomWeb.so",
                              "/usr/lib/orthanc/libOrthancDicomWeb.so.1.7")
CALLING_AET = "ANGIOFUSION"
SERVER_AET = "AFTESTPACS"


def _die_with_parent():
    """In the child before exec: the kernel sends SIGTERM when the test process dies, so a test
    that crashes (and never reaches atexit) still leaves no server behind."""
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def free_port():
    """A TCP port nothing listens on now (the kernel's pick for port 0)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dicomweb_plugin():
    for path in DICOMWEB_PLUGIN_CANDIDATES:
        if os.path.exists(path):
            return path
    return None


class Orthanc:
    """Start with Orthanc(dicomweb=True).start(); upload(path); stop() (also at exit)."""

    def __init__(self, dicomweb=False, calling_aet=CALLING_AET):
        self.folder = tempfile.mkdtemp(prefix="af_orthanc_")
        self.http_port = free_port()
        self.dicom_port = free_port()
        self.aet = SERVER_AET
        self.process = None
        self.log_path = os.path.join(self.folder, "orthanc.log")
        config = {
            "Name": "AngioFusionTest",
            "StorageDirectory": os.path.join(self.folder, "storage"),
            "IndexDirectory": os.path.join(self.folder, "index"),
            "HttpPort": self.http_port,
            "DicomPort": self.dicom_port,
            "DicomAet": self.aet,
            "DicomServerEnabled": True,
            "RemoteAccessAllowed": False,
            "AuthenticationEnabled": False,
            "DicomCheckCalledAet": True,
            # Only the AE title the tests call with may talk to this server.
            "DicomAlwaysAllowEcho": False,
            "DicomAlwaysAllowStore": False,
            "DicomAlwaysAllowFind": False,
            "DicomAlwaysAllowGet": False,
            "DicomAlwaysAllowMove": False,
            "DicomModalities": {"angiofusion": {"AET": calling_aet, "Host": "127.0.0.1", "Port": 11112,
                                                "AllowEcho": True, "AllowFind": True, "AllowGet": True,
                                                "AllowMove": False, "AllowStore": False}},
            "DicomScpTimeout": 30,
            "StableAge": 1,
            "SaveJobs": False,
            "HttpThreadsCount": 4,
            "Plugins": [],
        }
        if dicomweb:
            plugin = dicomweb_plugin()
            if plugin is None:
                raise RuntimeError("orthanc-dicomweb is not installed (scripts/install-deps.sh installs it)")
            config["Plugins"] = [plugin]
            config["DicomWeb"] = {"Enable": True, "Root": "/dicom-web/", "EnableWado": False}
        self.config_path = os.path.join(self.folder, "orthanc.json")
        with open(self.config_path, "w") as f:
            json.dump(config, f, indent=1)
        atexit.register(self.stop)

    @property
    def url(self):
        return "http://127.0.0.1:%d" % self.http_port

    @property
    def dicomweb_url(self):
        return self.url + "/dicom-web"

    def start(self, timeout=30.0):
        log = open(self.log_path, "ab")
        self.process = subprocess.Popen([ORTHANC, self.config_path], stdout=log, stderr=subprocess.STDOUT,
                                        cwd=self.folder, start_new_session=True,
                                        preexec_fn=_die_with_parent)
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError("Orthanc exited at start:\n" + self.log())
            try:
                with urllib.request.urlopen(self.url + "/system", timeout=2) as answer:
                    json.load(answer)
                if self._dicom_listening():
                    return self
            except OSError:
                pass
            time.sleep(0.1)
        self.stop()
        raise RuntimeError("Orthanc did not start within %g s:\n%s" % (timeout, self.log()))

    def _dicom_listening(self):
        try:
            with socket.create_connection(("127.0.0.1", self.dicom_port), timeout=1):
                return True
        except OSError:
            return False

    def log(self):
        try:
            with open(self.log_path, errors="replace") as f:
                return f.read()[-4000:]
        except OSError:
            return ""

    def upload(self, path):
        """POST one DICOM file to /instances; returns Orthanc's answer."""
        with open(path, "rb") as f:
            request = urllib.request.Request(self.url + "/instances", data=f.read(), method="POST",
                                             headers={"Content-Type": "application/dicom"})
        with urllib.request.urlopen(request, timeout=30) as answer:
            result = json.load(answer)
        if result.get("Status") not in ("Success", "AlreadyStored"):
            raise RuntimeError("Orthanc refused %s: %s" % (path, result))
        return result

    def kill(self):
        """Stop the server abruptly, as a crash or a pulled cable would (no goodbye to clients)."""
        if self.process and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=10)

    def stop(self):
        if self.process and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=10)
        self.process = None
        shutil.rmtree(self.folder, ignore_errors=True)
