"""The pvpython examples in README.md and every page of Documentation/ run as written (with the
plugin path they use replaced by the built one), and no pipeline object reports an error while
they run: a filter that fails with vtkErrorMacro raises nothing in Python, so
every proxy's VTK algorithm and its executive get an ErrorEvent observer when the proxy is made.
A block whose first line is SERVER_MARK needs a DICOM server: it is skipped here and run by the
DICOM Archive tests against their own Orthanc. Every page of one of the plugin's proxies (named by
its label) must show at least one example."""
import os
import re
import sys
import time
import traceback

from af_test_support import parse_args
from paraview import servermanager
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm

args = parse_args()
errors = []
SERVER_MARK = "# needs: a DICOM server"


@calldata_type(VTK_STRING)
def record_error(obj, event, message):
    errors.append("%s: %s" % (obj.GetClassName(), (message or "").strip()))
    print("ERROR EVENT from %s" % errors[-1])


original_init = servermanager.Proxy.__init__


def observed_init(self, *a, **kw):
    """Make the proxy, then watch its VTK algorithm (and executive) for errors."""
    original_init(self, *a, **kw)
    try:
        vtk_object = self.SMProxy.GetClientSideObject()
    except Exception:
        return
    if isinstance(vtk_object, vtkAlgorithm):
        vtk_object.AddObserver("ErrorEvent", record_error)
        vtk_object.GetExecutive().AddObserver("ErrorEvent", record_error)


servermanager.Proxy.__init__ = observed_init

# The observers must see a failing filter, or this test could not fail for one.
from paraview import simple  # noqa: E402
plugin = {"__name__": "probe"}  # LoadPlugin fills a namespace only when it is not empty
simple.LoadPlugin(args.plugin, remote=False, ns=plugin)
probe = plugin["FrameLocalization"](Input=simple.Wavelet(), FrameModel="AngioFusionPhantom", Modality="CT")
probe.UpdatePipeline()
if not any("Frame Localization" in e for e in errors):
    print("FAILED: a Frame Localization that fails reported no ErrorEvent; the observers do not work")
    sys.exit(1)
simple.Delete(probe)
errors.clear()
root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
written_path = "build/lib/paraview-5.11/plugins/AngioFusion/AngioFusion.so"
passed = failed = skipped = 0
pages = sorted(page for page in os.listdir(os.path.join(root, "Documentation")) if page.endswith(".md"))
documents = ["README.md"] + [os.path.join("Documentation", page) for page in pages]


def python_blocks(document):
    with open(os.path.join(root, document)) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


# Every proxy of the plugin that has a page (Documentation/<its label without spaces>.md) shows a
# runnable example there: its label is found from the plugin's own definitions, not from a list here.
definitions = servermanager.ProxyManager().GetProxyDefinitionManager()
documented = set()
for group in ("sources", "filters"):
    iterator = definitions.NewSingleGroupIterator(group)
    iterator.GoToFirstItem()
    while not iterator.IsDoneWithTraversal():
        prototype = servermanager.ProxyManager().GetPrototypeProxy(group, iterator.GetProxyName())
        if prototype is not None and prototype.GetXMLLabel():
            page = prototype.GetXMLLabel().replace(" ", "") + ".md"
            if page in pages:
                documented.add(page)
        iterator.GoToNextItem()
without_example = sorted(page for page in documented if not python_blocks(os.path.join("Documentation", page)))
print("%d proxy pages found; without a pvpython example: %s" % (len(documented), without_example or "none"))
if len(documented) < 10:
    print("FAILED: only %d proxy pages were found from the plugin's labels; the page lookup is broken"
          % len(documented))
    sys.exit(1)
# The examples are written to run from the repository's root (scripts/ on a relative path).
os.chdir(root)
for document in documents:
    blocks = python_blocks(document)
    for number, code in enumerate(blocks, start=1):
        if code.startswith(SERVER_MARK):
            skipped += 1
            continue
        code = code.replace(written_path, args.plugin)
        errors.clear()
        started = time.monotonic()
        try:
            exec(compile(code, "%s, python block %d" % (document, number), "exec"), {"__name__": "__doc__"})
        except Exception:
            failed += 1
            print("FAILED: %s, python block %d" % (document, number))
            traceback.print_exc()
            continue
        finally:
            # Progress, so that a run stopped by its time limit (under the sanitizers, say) shows
            # how far it got and which block was slow.
            print("%s, python block %d: %.1f s" % (document, number, time.monotonic() - started), flush=True)
        if errors:
            failed += 1
            print("FAILED: %s, python block %d: a pipeline object reported %d error(s): %s"
                  % (document, number, len(errors), errors[0]))
        else:
            passed += 1

for view in list(simple.GetViews()):
    simple.Delete(view)
for page in without_example:
    failed += 1
    print("FAILED: Documentation/%s documents a proxy but shows no pvpython example" % page)
print("%d passed, %d failed, %d skipped (they need a DICOM server; the DICOM Archive tests run them)"
      % (passed, failed, skipped))
sys.exit(1 if failed or passed == 0 else 0)
