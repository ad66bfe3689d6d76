"""Run inside the ParaView GUI (paraview --plugins=AngioFusion --script=this): the GUI loaded the
plugin by name from its search path, and the phantom can be created, shown and rendered there, and
the DICOM Archive made there."""
import os

from paraview import servermanager
from paraview.simple import *

checks = []
prototype = servermanager.ProxyManager().GetPrototypeProxy("sources", "StereotacticPhantom")
checks.append(("the GUI loaded AngioFusion from --plugins", prototype is not None))
if prototype is not None:
    hints = prototype.GetHints()
    menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
    checks.append(("the phantom is in the Stereotaxy menu category",
                   menu is not None and menu.GetAttribute("category") == "Stereotaxy"))
    phantom = StereotacticPhantom(GenerateAngiograms=0, SliceDimensions=[64, 64], PixelSpacing=[4, 4],
                                  NumberOfSlices=16, SliceSpacing=8, SliceThickness=8)
    display = Show(phantom)
    Render()
    checks.append(("the GUI shows the phantom's volume",
                   phantom.GetDataInformation(0).GetNumberOfPoints() == 64 * 64 * 16))
    # The DICOM Archive's panel (its transport-dependent widgets, the cache folder chooser) is
    # built when it becomes the active source; with no server named it asks nothing.
    archive = DICOMArchive()
    SetActiveSource(archive)
    archive.UpdatePipelineInformation()
    checks.append(("the DICOM Archive is made in the GUI and waits for a server",
                   list(archive.GetPropertyValue("SeriesUIDList")) == ["None"]))
failed = [name for name, ok in checks if not ok]
for name, ok in checks:
    print(("ok: " if ok else "FAILED: ") + name)
print("%d passed, %d failed" % (len(checks) - len(failed), len(failed)), flush=True)
# The GUI would wait for its user; leave now with the verdict.
os._exit(1 if failed else 0)
