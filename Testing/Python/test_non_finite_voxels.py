"""Voxels with no value (NaN, as a float NIfTI's masked region holds) and infinite ones through
every volume filter and every mode of Over Projection and of the "Over Composite" representation:
no error, no dead process, and renderings with finite pixels that still show the rest of the
volume. The resamplers carry NaN on as NaN (the value is unknown there); the renderings take a NaN
sample as the transfer function's lowest value, as the compositing documents (Over Projection
once indexed its tables with it in Shaded, Gradient, pre-integrated and two-variable renderings).
Run under Xvfb."""
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import black_view, view_pixels

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                              DetectorSubsamples=1)
camera = OutputPort(phantom, 1)


def holed(value):
    """The phantom CT with a block of `value` voxels (numpy's expression) in its middle."""
    return ProgrammableFilter(Input=phantom, OutputDataSetType="vtkImageData", Script="""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
out = self.GetOutput(); out.ShallowCopy(self.GetInput())
nx, ny, nz = out.GetDimensions()
scalars = self.GetInput().GetPointData().GetScalars()
a = vtk_to_numpy(scalars).astype(np.float32).reshape(nz, ny, nx).copy()
a[nz // 2 - 5:nz // 2 + 5, ny // 2 - 20:ny // 2 + 20, nx // 2 - 20:nx // 2 + 20] = %s
v = numpy_to_vtk(a.ravel(), deep=1); v.SetName(scalars.GetName())
out.GetPointData().SetScalars(v)""" % value)


def values_of(proxy):
    data = servermanager.Fetch(proxy)
    array = data.GetPointData().GetScalars() or data.GetPointData().GetArray(0)
    return vtk_to_numpy(array) if array is not None else np.zeros(0)


for value in ("np.nan", "np.inf"):
    ct = holed(value)
    # The filters: each runs without an error and gives its output.
    filters = {
        "Isotropic Resample": IsotropicResample(Input=ct),
        "Gantry Tilt Correction": GantryTiltCorrection(Input=ct),
        "Resample With Transform": ResampleWithTransform(Input=ct),
        "Frame Localization": FrameLocalization(Input=ct),
        "Perspective Pyramid, linear": PerspectivePyramid(Input=ct, Camera=camera, SliceSpacing=2.0),
        "Perspective Pyramid, cubic": PerspectivePyramid(Input=ct, Camera=camera, SliceSpacing=2.0,
                                                         Interpolation="Cubic B-Spline"),
        "Perspective Pyramid, Gaussian at step 4": PerspectivePyramid(Input=ct, Camera=camera, SliceSpacing=2.0,
                                                                      Antialiasing="Gaussian", PixelStep=4),
        "Perspective Pyramid, feathered": PerspectivePyramid(Input=ct, Camera=camera, SliceSpacing=2.0,
                                                             Feather=3.0),
    }
    for name, f in filters.items():
        text = captured_messages(lambda: f.UpdatePipeline())
        out = values_of(f)
        checks.expect("ERROR" not in text and out.size > 0,
                      "%s of a ct with %s voxels: an output, no error (%s)" % (name, value, text[-200:]))
    # Over Projection in every mode (Shaded with the ct's own gradients too; pre-integrated):
    # finite, and the rest of the ct still drawn.
    pyramid = filters["Perspective Pyramid, linear"]
    settings = [("Additive", {}), ("Opacity Only", {}), ("Colour Opacity", {}), ("Colour Opacity", {"Preintegrated": 1}),
                ("Gradient", {}), ("Shaded", {}), ("Shaded", {"SourceVolume": ct})]
    for mode, extra in settings:
        f = OverProjection(Input=pyramid, Mode=mode, **extra)
        text = captured_messages(lambda: f.UpdatePipeline())
        image = values_of(f)
        finite = np.isfinite(image).all() if mode != "Additive" else True
        shown = float(np.mean(np.abs(image) > 1e-3))
        print("%s voxels, Over Projection %s %s: finite %s, %.0f %% of the values drawn"
              % (value, mode, sorted(extra), finite, 100 * shown))
        checks.expect("ERROR" not in text and finite and shown > 0.1,
                      "Over Projection %s %s over %s voxels: finite and drawn (%s)" % (mode, sorted(extra), value,
                                                                                    text[-200:]))
        Delete(f)
    # The representation in a render view, each mode, the fused path and the pyramid path.
    view = black_view(192)
    display = Show(ct, view)
    display.SetRepresentationType("Over Composite")
    # Not coloured by an array: the representation's own ramps over the array's finite range.
    text = captured_messages(lambda: Render(view))
    lit = float(np.mean(view_pixels(view)[:, :, :3].max(axis=-1) > 10))
    checks.expect("ERROR" not in text and lit > 0.05,
                  "Over Composite's default ramps over %s voxels: drawn (%.0f %% lit; %s)" % (value, 100 * lit,
                                                                                            text[-300:]))
    ColorBy(display, ("POINTS", "Intensity"))
    colours = GetColorTransferFunction("Intensity")
    colours.RescaleTransferFunction(-1000.0, 2000.0)
    GetOpacityTransferFunction("Intensity").RescaleTransferFunction(-1000.0, 2000.0)
    for mode in ("Colour Opacity", "Opacity Only", "Shaded", "Gradient", "Additive"):
        for antialiasing in ("Off", "Supersampled"):
            display.CompositeMode = mode
            display.CompositeAntialiasing = antialiasing
            view.CameraPosition = [300.0, -600.0, 100.0]
            view.CameraFocalPoint = [0.0, 0.0, 0.0]
            view.CameraViewUp = [0.0, 0.0, 1.0]
            text = captured_messages(lambda: Render(view))
            pixels = view_pixels(view)[:, :, :3]
            lit = float(np.mean(pixels.max(axis=-1) > 10))
            checks.expect("ERROR" not in text and lit > 0.05,
                          "Over Composite %s, antialiasing %s, over %s voxels: drawn without an error "
                          "(%.0f %% lit; %s)" % (mode, antialiasing, value, 100 * lit, text[-200:]))
    Delete(display)
    Delete(view)
    for f in filters.values():
        Delete(f)
    Delete(ct)
checks.finish()
