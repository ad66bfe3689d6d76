"""One AngioFusion pipeline run by pvbatch on however many MPI ranks it was started with: the
phantom's CT localised, its angiogram's pellets found and its camera recovered, the CT warped into
that camera's pyramid and rendered (Colour Opacity and Additive); a gantry-tilted phantom corrected
and made isotropic; a real MRI read and made isotropic; ParaView's own Wavelet (which splits by
pieces) made isotropic; the localised CT shown as "Over Composite" (Colour Opacity, Shaded and
Additive) and as ParaView's "Volume"; the Wavelet itself (split between the ranks) as "Over
Composite".

Every output port of the first rank (where AngioFusion computes everything its input does not
split; pvbatch runs this script there) and the size of the second rank's (which must hold nothing)
go into <output>/data.npz. So do the extent, grid and values' digest of each rank's piece of what
is split between the ranks, as a ParaView filter downstream asks for it: the MRI as the Medical
Volume Reader reads it, and Isotropic Resample of the MRI and of the Wavelet (on one rank the whole
volumes). The screenshots go to <output>/*.png, how "Over Composite" shared its marches between
the ranks to <output>/march.json; test_mpi_ranks.py compares the runs."""
import argparse
import json
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

import paraview.simple
from paraview import servermanager
from paraview.simple import *

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--output", required=True)
parser.add_argument("--mri", required=True)
parser.add_argument("--connect", type=int, help="the port of a pvserver on 127.0.0.1 to run the pipeline on")
parser.add_argument("--remote-render", action="store_true",
                    help="with --connect: the server renders every image (and its ranks' timer logs say who marched)")
args = parser.parse_args()
if args.connect:
    # The server loaded the plugin at start-up; the client needs it too (its representations).
    Connect("127.0.0.1", args.connect)
    LoadPlugin(args.plugin, remote=False, ns=globals())
    plugins = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()
    if not plugins.FulfillPluginRequirements(servermanager.ActiveConnection.Session, True):
        sys.exit("the plugin's requirements on client and server are not met")
    ranks = 1
else:
    LoadPlugin(args.plugin, remote=False, ns=globals())
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
os.makedirs(args.output, exist_ok=True)

phantom = StereotacticPhantom(Modality="CT")
localized = FrameLocalization(Input=OutputPort(phantom, 0))
detection = AngiogramFiducialDetection(Input=OutputPort(phantom, 1))
camera = AngiogramCamera(Input=OutputPort(detection, 2), Markers=OutputPort(detection, 1),
                         Angiogram=OutputPort(phantom, 1))
pyramid = PerspectivePyramid(Input=localized, Camera=camera, SliceSpacing=2.0)
colour = OverProjection(Input=pyramid)
radiograph = OverProjection(Input=pyramid, Mode="Additive", AdditiveOffset=1000.0)
tilted = StereotacticPhantom(Modality="CT", GantryTilt=12.0, SliceDimensions=[128, 128], NumberOfSlices=40,
                             PixelSpacing=[1.6, 1.6], SliceSpacing=4.0, GenerateAngiograms=0)
corrected = GantryTiltCorrection(Input=OutputPort(tilted, 0))
cubic = IsotropicResample(Input=corrected)
mri = IsotropicResample(Input=MedicalVolumeReader(FileName=args.mri), VoxelSize=2.0)
# Upsampled by the cubic B-spline: its prefilter reads whole lines along the split axis.
wavelet = IsotropicResample(Input=Wavelet(WholeExtent=[-20, 20, -20, 20, -10, 10]), VoxelSize=0.75)
stages = {"phantom": phantom, "localized": localized, "detection": detection, "camera": camera,
          "pyramid": pyramid, "colour": colour, "radiograph": radiograph, "corrected": corrected,
          "cubic": cubic}
# Split between the ranks: each resamples its piece of a volume that its input splits.
# Gantry Tilt Correction of the MRI with its minimum as the fill (every rank reads the whole
# volume), and of a Wavelet split along its slices with a fixed fill (every rank reads only the
# slices of its piece).
tilt = GantryTiltCorrection(Input=MedicalVolumeReader(FileName=args.mri), UserTilt=1, TiltAngle=10.0)
tilt_slab = GantryTiltCorrection(Input=Wavelet(WholeExtent=[-10, 10, -12, 12, -30, 30]), UserTilt=1,
                                 TiltAngle=-8.0, TiltAxis=1, OutputExtent="Pad To Data",
                                 FillWithMinimum=0, FillValue=-5.0)
split_stages = {"mri": mri, "wavelet": wavelet, "tilt": tilt, "tilt_slab": tilt_slab}


def arrays(data, prefix, out):
    """Every array of a fetched data object, and its shape, under `prefix`."""
    out[prefix + "/class"] = np.array(data.GetClassName())
    if data.IsA("vtkImageData"):
        out[prefix + "/extent"] = np.array(data.GetExtent())
        out[prefix + "/origin"] = np.array(data.GetOrigin())
        out[prefix + "/spacing"] = np.array(data.GetSpacing())
    if data.IsA("vtkPointSet"):
        points = data.GetPoints()
        out[prefix + "/points"] = vtk_to_numpy(points.GetData()) if points else np.zeros((0, 3))
    groups = [("field", data.GetFieldData())]
    if data.IsA("vtkDataSet"):
        groups += [("point", data.GetPointData()), ("cell", data.GetCellData())]
    if data.IsA("vtkTable"):
        groups.append(("row", data.GetRowData()))
    for group, attributes in groups:
        for a in range(attributes.GetNumberOfArrays()):
            array = attributes.GetArray(a)
            if array is not None:  # numeric arrays; string arrays are compared by the field data's numbers
                out["%s/%s/%s" % (prefix, group, array.GetName())] = vtk_to_numpy(array).copy()


def size_on_second_rank(proxy, port):
    """How many points (or rows) the second rank holds of an output: counted there, and only the
    count brought to this rank (fetching a large output itself costs more than computing it)."""
    count = ProgrammableFilter(Input=OutputPort(proxy, port), OutputDataSetType="vtkTable", Script="""
from vtkmodules.vtkCommonCore import vtkIdTypeArray
data = self.GetInputDataObject(0, 0)
size = vtkIdTypeArray(); size.SetName("Size")
size.InsertNextValue(data.GetNumberOfPoints() if data.IsA("vtkDataSet") else data.GetNumberOfRows())
self.GetOutput().AddColumn(size)""")
    size = servermanager.Fetch(count, 1).GetColumnByName("Size").GetValue(0)
    Delete(count)
    return size


def pieces_of(proxy, ranks):
    """The extent and the float32 values' SHA-256 of every rank's piece of an image output, as a
    ParaView filter downstream asks for them (piece r of N on rank r), counted on each rank."""
    probe = ProgrammableFilter(Input=proxy, OutputDataSetType="vtkTable", Script="""
import hashlib
import numpy as np
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkStringArray
from vtkmodules.util.numpy_support import vtk_to_numpy
data = self.GetInputDataObject(0, 0)
held = data.GetNumberOfPoints() > 0
extent = vtkIntArray(); extent.SetName("Extent"); extent.SetNumberOfComponents(6)
extent.InsertNextTuple(data.GetExtent() if held else (0, -1, 0, -1, 0, -1))
grid = vtkDoubleArray(); grid.SetName("Grid"); grid.SetNumberOfComponents(6)
grid.InsertNextTuple(tuple(data.GetOrigin()) + tuple(data.GetSpacing()) if held else (0,) * 6)
digest = vtkStringArray(); digest.SetName("Digest")
values = vtk_to_numpy(data.GetPointData().GetScalars()).astype(np.float32) if held else np.zeros(0, np.float32)
digest.InsertNextValue(hashlib.sha256(np.ascontiguousarray(values).tobytes()).hexdigest())
self.GetOutput().AddColumn(extent); self.GetOutput().AddColumn(grid); self.GetOutput().AddColumn(digest)""")
    pieces = []
    for r in range(ranks):
        table = servermanager.Fetch(probe, r) if ranks > 1 else servermanager.Fetch(probe)
        pieces.append([list(map(int, table.GetColumnByName("Extent").GetTuple(0))),
                       table.GetColumnByName("Digest").GetValue(0),
                       list(table.GetColumnByName("Grid").GetTuple(0))])
    Delete(probe)
    return pieces


data = {}
if not args.connect:
    # The Medical Volume Reader reads the piece each rank is asked for (ParaView's filters split
    # their work so); AngioFusion's filters ask for the whole volume on the first rank ("mri").
    # Isotropic Resample of a split volume resamples each rank's piece from the input samples it
    # needs.
    reader = MedicalVolumeReader(FileName=args.mri)
    for name, proxy in [("reader", reader)] + list(split_stages.items()):
        proxy.UpdatePipeline()
        whole = proxy.GetClientSideObject().GetOutputDataObject(0)
        if ranks == 1:
            data["split/%s/whole" % name] = vtk_to_numpy(whole.GetPointData().GetScalars()).astype(np.float32)
            data["split/%s/extent" % name] = np.array(whole.GetExtent())
            data["split/%s/grid" % name] = np.array(tuple(whole.GetOrigin()) + tuple(whole.GetSpacing()))
        pieces = pieces_of(proxy, ranks)
        data["split/%s/pieces/extent" % name] = np.array([p[0] for p in pieces])
        data["split/%s/pieces/digest" % name] = np.array([p[1] for p in pieces])
        data["split/%s/pieces/grid" % name] = np.array([p[2] for p in pieces])
    Delete(reader)
if ranks == 1:
    stages.update(split_stages)  # whole on one process, also compared with the client-server run
for name, proxy in stages.items():
    ports = proxy.SMProxy.GetNumberOfOutputPorts()
    for port in range(ports):
        if args.connect:
            # The data lives on the server; the pyramid (260 MB) is compared through its renderings.
            if name != "pyramid":
                arrays(servermanager.Fetch(proxy, 0, idx=port), "%s/%d/first" % (name, port), data)
            continue
        # pvbatch runs this script on the first rank: its objects are that rank's.
        proxy.UpdatePipeline()
        arrays(proxy.GetClientSideObject().GetOutputDataObject(port), "%s/%d/first" % (name, port), data)
        if ranks > 1:
            data["%s/%d/second/size" % (name, port)] = np.array(size_on_second_rank(proxy, port))
np.savez_compressed(os.path.join(args.output, "data.npz"), **data)

# The localised CT as "Over Composite" and as ParaView's own "Volume", same maps and camera.
paraview.simple._DisableFirstRenderCameraReset()
view = CreateRenderView(ViewSize=[400, 400], OrientationAxesVisibility=0, Background=[0.1, 0.1, 0.1])
view.UseColorPaletteForBackground = 0
if args.remote_render:
    # Every image made by the server's ranks, and their timer logs kept.
    from paraview.benchmark import logbase
    GetSettingsProxy("RenderViewSettings").RemoteRenderThreshold = 0.0
    view.RemoteRenderThreshold = 0.0
    logbase.maximize_logs()
lut = GetColorTransferFunction("Intensity")
lut.ApplyPreset("Black-Body Radiation", True)
lut.RescaleTransferFunction(-1000.0, 2000.0)
opacity = GetOpacityTransferFunction("Intensity")
opacity.Points = [-1000.0, 0.0, 0.5, 0.0, 300.0, 0.01, 0.5, 0.0, 2000.0, 0.3, 0.5, 0.0]
view.CameraPosition = [420.0, -560.0, 300.0]  # before anything shows: every render uses it
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraViewAngle = 30.0
march = {}


def march_of(display, key):
    """How the last marched view was shared between the ranks (the representation's information)."""
    display.UpdatePropertyInformation()
    march[key] = {name: display.GetPropertyValue(name)
                  for name in ("LastRenderPath", "LastMarchRanks", "LastMarchSamples", "LastLocalMarchSamples")}


for representation in ("Over Composite", "Volume"):
    display = Show(localized, view)
    display.SetRepresentationType(representation)
    ColorBy(display, ("POINTS", "Intensity"))
    display.LookupTable, display.ScalarOpacityFunction = lut, opacity
    Render(view)
    if representation == "Over Composite":
        # Read after the render that marched: the screenshot's render of the same view reads the
        # samples it kept (one process) and interpolates none.
        march_of(display, "OverComposite")
    SaveScreenshot(os.path.join(args.output, representation.replace(" ", "") + ".png"), view,
                   ImageResolution=[400, 400])
    if representation == "Over Composite":
        # Without depth peeling VTK's translucency writes no depth, by which ParaView composites
        # the ranks' images: the first rank's image is then drawn in the opaque pass.
        view.DepthPeeling = 0
        Render(view)
        SaveScreenshot(os.path.join(args.output, "OverCompositeNoPeeling.png"), view, ImageResolution=[400, 400])
        view.DepthPeeling = 1
        # The other marched modes, in a second camera: on N ranks each rank marches a depth
        # segment of every ray.
        view.CameraPosition = [-500.0, -380.0, -260.0]
        for mode in ("Shaded", "Additive"):
            display.CompositeMode = mode
            Render(view)
            name = "OverComposite" + mode
            march_of(display, name)
            SaveScreenshot(os.path.join(args.output, name + ".png"), view, ImageResolution=[400, 400])
        display.CompositeMode = "Colour Opacity"
        view.CameraPosition = [420.0, -560.0, 300.0]
    Hide(localized, view)
# ParaView's own Wavelet, which it splits between the ranks: the pieces are gathered onto the
# first rank and the march shared as for a volume held whole (each rank drawing its own piece
# would blend them in no depth order).
pieces = Wavelet(WholeExtent=[-20, 20, -20, 20, -10, 10])
display = Show(pieces, view)
display.SetRepresentationType("Over Composite")
ColorBy(display, ("POINTS", "RTData"))
wavelet_lut = GetColorTransferFunction("RTData")
wavelet_lut.RescaleTransferFunction(40.0, 280.0)
GetOpacityTransferFunction("RTData").Points = [40.0, 0.0, 0.5, 0.0, 280.0, 0.6, 0.5, 0.0]
view.CameraPosition = [90.0, -120.0, 60.0]
Render(view)
march_of(display, "Wavelet")
SaveScreenshot(os.path.join(args.output, "OverCompositeWavelet.png"), view, ImageResolution=[400, 400])
Hide(pieces, view)
Delete(view)
if args.remote_render:
    # Each server rank's timer log: the first marches the rays ("march the rays"), the others
    # their depth segment of them.
    timers = servermanager.vtkPVTimerInformation()
    timers.SetLogThreshold(0.0)
    servermanager.ActiveConnection.Session.GatherInformation(servermanager.vtkSMSession.SERVERS, timers, 0)
    march["server ranks"] = [{"marches": timers.GetLog(i).count("Over Composite: march the rays"),
                              "segments": timers.GetLog(i).count("Over Composite: march a depth segment")}
                             for i in range(timers.GetNumberOfLogs())]
with open(os.path.join(args.output, "march.json"), "w") as f:
    json.dump(march, f, indent=1)
print("AngioFusion pipeline on %d rank(s): %d arrays written" % (ranks, len(data)))
