"""Pipeline information: what Frame Localization and Perspective Pyramid announce in RequestInformation
(whole extent, origin, spacing, direction) is what their RequestData produces, and a pyramid whose
inputs announce their geometry (the volume resampled to frame axes, the phantom's angiogram as the
camera) learns its extent without running them.

A camera held as data by a trivial producer (a table made in Python) is its own announcement. Frame
Localization's rewritten geometry follows the frameFromScanner fitted to the data: it announces the
extent only, and the pyramid downstream of it learns its extent from the data (see
vtkAFPerspectivePyramid.cxx, ReadUpstreamData)."""
import numpy as np
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP

from af_test_support import Checks, load_plugin, parse_args
from af_measure import camera_table, field_matrix, source_of

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()


def announced(proxy, port=0):
    """What the proxy's algorithm announces on an output: extent, origin, spacing, direction (None
    for a key it does not announce)."""
    algorithm = proxy.GetClientSideObject()
    algorithm.UpdateInformation()
    info = algorithm.GetOutputInformation(port)
    keys = (SDDP.WHOLE_EXTENT(), vtkDataObject.ORIGIN(), vtkDataObject.SPACING(), vtkDataObject.DIRECTION())
    return [np.array(info.Get(k)) if info.Has(k) else None for k in keys]


def produced(proxy, port=0):
    """What the proxy's algorithm makes on an output, in the same order as announced()."""
    algorithm = proxy.GetClientSideObject()
    algorithm.Update(port)
    image = algorithm.GetOutputDataObject(port)
    matrix = image.GetDirectionMatrix()
    direction = np.array([matrix.GetElement(r, c) for r in range(3) for c in range(3)])
    return [np.array(image.GetExtent()), np.array(image.GetOrigin()), np.array(image.GetSpacing()), direction]


def same_geometry(proxy, what, port=0, expect_all=True):
    told, made = announced(proxy, port), produced(proxy, port)
    checks.expect(made[0][1] >= made[0][0], "%s: the output is not empty" % what)
    for name, a, b in zip(("whole extent", "origin", "spacing", "direction"), told, made):
        if a is None:
            checks.expect(not expect_all, "%s: the %s is announced" % (what, name))
            continue
        checks.expect(a.shape == b.shape and np.array_equal(a, b),
                      "%s: the announced %s %s is the one produced %s" % (what, name, a, b))
    return told, made


class Executions:
    """Counts the executions (RequestData) of the algorithms behind some proxies."""

    def __init__(self, *proxies):
        self.count = 0
        for proxy in proxies:
            proxy.GetClientSideObject().AddObserver(vtkCommand.StartEvent, self.started)

    def started(self, caller, event):
        self.count += 1


def phantom_ct():
    return StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                               DetectorSubsamples=1)


# Frame Localization, resampled to frame axes: the grid follows from the model, announced whole.
phantom = phantom_ct()
resampled = FrameLocalization(Input=phantom, OutputGeometry="Resample To Frame Axes")
same_geometry(resampled, "Frame Localization, resampled to frame axes (the model the phantom announces)")
same_geometry(FrameLocalization(Input=phantom, OutputGeometry="Resample To Frame Axes", FrameModel="AngioFusionPhantom",
                                OutputSpacing=1.5),
              "Frame Localization, resampled to frame axes (a named model, 1.5 mm)")

# Rewritten geometry: the extent is announced; origin, spacing and direction follow the fit and
# are not announced (rather than announced as the scanner's, which RequestData then replaces).
rewritten = FrameLocalization(Input=phantom)
told, made = same_geometry(rewritten, "Frame Localization, rewritten geometry", expect_all=False)
checks.expect(told[1] is None and told[2] is None and told[3] is None,
              "rewritten geometry: origin, spacing and direction are left to the data")
scanner = produced(phantom)
checks.expect(not np.allclose(made[1], scanner[1]), "rewritten geometry: the origin is the frame's, not the scanner's")

# Perspective Pyramid on announced inputs: it plans from pipeline information; nothing upstream runs.
# The pyramid's proxy is made on inputs already up to date and then connected, in VTK, to a fresh
# phantom and localisation: ParaView's property domains read the data information of a new proxy's
# inputs, which updates them; what is checked here is the pipeline itself.
fresh = phantom_ct()
frame_axes = FrameLocalization(Input=fresh, OutputGeometry="Resample To Frame Axes")
executions = Executions(fresh, frame_axes)
for step in (1, 2):
    pyramid = PerspectivePyramid(Input=resampled, Camera=OutputPort(phantom, 1), PixelStep=step)
    algorithm = pyramid.GetClientSideObject()
    algorithm.SetInputConnection(0, frame_axes.GetClientSideObject().GetOutputPort(0))
    algorithm.SetInputConnection(1, fresh.GetClientSideObject().GetOutputPort(1))
    before = executions.count
    told = announced(pyramid)
    checks.expect(executions.count == before, "PixelStep %d: announcing the pyramid runs neither the "
                  "phantom nor the localisation (%d executions)" % (step, executions.count - before))
    checks.expect(step > 1 or fresh.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints() == 0,
                  "PixelStep %d: the phantom's volume is not made by the announcement" % step)
    same_geometry(pyramid, "Perspective Pyramid on frame axes, PixelStep %d" % step)
    checks.expect(executions.count >= 2, "PixelStep %d: updating the pyramid runs its inputs (the count "
                  "works: %d executions)" % (step, executions.count))
    Delete(pyramid)

# A camera held as data by a trivial producer (a table made in Python; the representation gives its
# view camera so) is its own announcement: planning from it runs nothing upstream either.
P = field_matrix(servermanager.Fetch(phantom, idx=1).GetFieldData(), "ProjectionMatrix", 3, 4)
table = source_of(camera_table(P))
fresh = phantom_ct()
frame_axes = FrameLocalization(Input=fresh, OutputGeometry="Resample To Frame Axes")
executions = Executions(fresh, frame_axes)
pyramid = PerspectivePyramid(Input=resampled, Camera=table)
pyramid.GetClientSideObject().SetInputConnection(0, frame_axes.GetClientSideObject().GetOutputPort(0))
told = announced(pyramid)
checks.expect(executions.count == 0 and told[0] is not None,
              "a camera table: the pyramid announces its extent and runs nothing upstream (%d executions)"
              % executions.count)
same_geometry(pyramid, "Perspective Pyramid with a camera table")
Delete(pyramid)

# On the rewritten geometry (a fit) the extent comes from the inputs' data: still what RequestData
# makes.
angiogram = OutputPort(phantom, 1)
same_geometry(PerspectivePyramid(Input=rewritten, Camera=angiogram), "Perspective Pyramid on rewritten geometry")
same_geometry(PerspectivePyramid(Input=resampled, Camera=angiogram, ImageSize=[600, 560]),
              "Perspective Pyramid with ImageSize set")

checks.finish()
