"""Shared helpers for AngioFusion's pvpython tests: arguments, plugin loading, checks, error capture."""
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
