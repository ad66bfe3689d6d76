"""The plugin loads in pvpython, its proxies sit in the Stereotaxy category with documented
properties, and the Python trace records them."""
from af_test_support import Checks, load_plugin, parse_args, undocumented_properties

from paraview import servermanager, smtrace
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

checks.expect("StereotacticPhantom" in globals(), "paraview.simple gained StereotacticPhantom")

prototype = servermanager.ProxyManager().GetPrototypeProxy("sources", "StereotacticPhantom")
checks.expect(prototype is not None, "the sources group holds StereotacticPhantom")
hints = prototype.GetHints()
menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
checks.expect(menu is not None and menu.GetAttribute("category") == "Stereotaxy",
              "the phantom is listed under the Stereotaxy menu category")
checks.expect(prototype.GetXMLLabel() == "Stereotactic Phantom", "its label is 'Stereotactic Phantom'")
checks.expect(prototype.GetNumberOfOutputPorts() == 6, "it has six output ports: volume, four angiograms, truth")
checks.expect([prototype.GetOutputPortName(i) for i in range(6)] == ["Volume", "PA_Left", "PA_Right", "LAT_Left", "LAT_Right", "Truth"], "its ports are named")

# File > Open's reader, and its twin for Sources > Stereotaxy (ParaView 5.11's menus leave out
# readers), which also keeps earlier state files loading under the old name.
reader = servermanager.ProxyManager().GetPrototypeProxy("sources", "AFMedicalVolumeReader")
checks.expect(reader is not None, "the sources group holds AFMedicalVolumeReader")
factory = reader.GetHints().FindNestedElementByName("ReaderFactory") if reader else None
extensions = factory.GetAttribute("extensions").split() if factory else []
checks.expect({"nii", "nii.gz", "dcm"} <= set(extensions), "File > Open offers the reader for .nii, .nii.gz, .dcm")
twin = servermanager.ProxyManager().GetPrototypeProxy("sources", "MedicalVolumeReader")
twin_hints = twin.GetHints() if twin else None
checks.expect(twin is not None and twin_hints.FindNestedElementByName("ReaderFactory") is None
              and twin_hints.FindNestedElementByName("ShowInMenu").GetAttribute("category") == "Stereotaxy"
              and twin.GetXMLLabel() == "Medical Volume Reader",
              "MedicalVolumeReader, without a ReaderFactory hint, is in Sources > Stereotaxy")

archive = servermanager.ProxyManager().GetPrototypeProxy("sources", "DICOMArchive")
checks.expect(archive is not None, "the sources group holds DICOMArchive")
hint = archive.GetHints().FindNestedElementByName("ShowInMenu") if archive else None
checks.expect(hint is not None and hint.GetAttribute("category") == "Stereotaxy", "DICOM Archive is in Stereotaxy")
checks.expect(archive is not None and archive.GetXMLLabel() == "DICOM Archive", "its label is 'DICOM Archive'")

filters = []
for name in ("GantryTiltCorrection", "IsotropicResample", "LandmarkRegistration", "ResampleWithTransform",
             "FrameLocalization", "StereoTriangulation", "AngiogramCamera", "AngiogramFiducialDetection"):
    proxy = servermanager.ProxyManager().GetPrototypeProxy("filters", name)
    checks.expect(proxy is not None, "the filters group holds %s" % name)
    hint = proxy.GetHints().FindNestedElementByName("ShowInMenu") if proxy else None
    checks.expect(hint is not None and hint.GetAttribute("category") == "Stereotaxy", "%s is in Stereotaxy" % name)
    filters += [proxy] if proxy else []

# Every property a user sees is documented in the GUI.
undocumented = undocumented_properties([prototype, reader] + ([twin] if twin else []) + ([archive] if archive else []) + filters)
checks.expect(not undocumented, "undocumented properties: %s" % undocumented)

# The trace records the source and a changed property, so a GUI session can be replayed.
smtrace.start_trace()
phantom = StereotacticPhantom(registrationName="Phantom", GantryTilt=12.5, Modality="MR")
trace = smtrace.stop_trace()
checks.expect("StereotacticPhantom(" in trace, "the trace creates the phantom")
checks.expect("GantryTilt = 12.5" in trace, "the trace records GantryTilt")
checks.expect("Modality = 'MR'" in trace, "the trace records the modality by name")

checks.finish()
