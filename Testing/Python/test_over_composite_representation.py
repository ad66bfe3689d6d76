"""The "Over Composite" representation in a render view: a Perspective Pyramid shown this way is
drawn in the angiogram's pixel plane as Over Projection's composite, with the view's colour and
opacity maps. Rendered under Xvfb at one screen pixel per angiogram pixel: the screen shows the
composite (straight alpha over the black background) to within byte quantisation and
texture sampling; a change of opacity map or mode redraws without warping the volume again. A
plain volume is composited in the view's own perspective camera and lands on the screen pixels
of that camera's pyramid; a parallel camera is refused with a message."""
import builtins

import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import black_view, camera_table, image_from_array, source_of, view_pixels

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                              DetectorSubsamples=1)
ct = FrameLocalization(Input=phantom)
pyramid = PerspectivePyramid(Input=ct, Camera=OutputPort(phantom, 1), SliceSpacing=2.0)
pyramid.UpdatePipeline()
extent = pyramid.GetDataInformation().GetExtent()

view = black_view(512)
display = Show(pyramid, view)
display.SetRepresentationType("Over Composite")
ColorBy(display, ("POINTS", "Intensity"))
colours = GetColorTransferFunction("Intensity")
colours.ApplyPreset("Black-Body Radiation", True)
colours.RescaleTransferFunction(-200.0, 2000.0)
opacity = GetOpacityTransferFunction("Intensity")
opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
display.CompositeMode = "Colour Opacity"
display.ScalarOpacityUnitDistance = 1.0
# The Volume representation's lighting is the shading's.
display.Ambient, display.Diffuse, display.Specular = 0.3, 0.7, 0.0


def look_at_pixels():
    """ParaView's 2D camera over the angiogram's pixel plane, from +z with +v up: screen pixel
    (x, y from the bottom) = angiogram pixel (u, v)."""
    Render(view)
    view.CameraParallelProjection = 1
    view.CameraPosition = [255.5, 255.5, 1000.0]
    view.CameraFocalPoint = [255.5, 255.5, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelScale = 256.0
    Render(view)


def view_rendering(proxy, margin=0):
    """Over Projection's rendering laid on the 512 x 512 view's pixels (premultiplied RGB over black,
    room for `margin` pixels past the view's edge), and the inner pixels to compare."""
    image = servermanager.Fetch(proxy)
    e = image.GetExtent()
    expected = np.zeros((512 + margin, 512 + margin, 3))
    expected[e[2]:e[3] + 1, e[0]:e[1] + 1] = vtk_to_numpy(image.GetPointData().GetArray("Rendering")).reshape(
        e[3] - e[2] + 1, e[1] - e[0] + 1, 4)[..., :3]
    inside = (slice(max(e[2], 0) + 2, min(e[3], 511) - 1), slice(max(e[0], 0) + 2, min(e[1], 511) - 1))
    return expected, inside


def screen():
    # VTK's rows run upwards, as v does in this camera: row index = v.
    return view_pixels(view)[:, :, :3] / 255.0


def composite_of(mode):
    reference = OverProjection(Input=pyramid, Mode=mode, ColorTransferFunction=colours,
                               OpacityTransferFunction=opacity, ScalarOpacityUnitDistance=1.0,
                               Ambient=0.3, Diffuse=0.7, Specular=0.0)
    image = servermanager.Fetch(reference)
    e = image.GetExtent()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("Rendering")).reshape(e[3] - e[2] + 1, e[1] - e[0] + 1, 4)
    full = np.zeros((512, 512, 3))
    full[e[2]:e[3] + 1, e[0]:e[1] + 1] = rgba[..., :3]  # premultiplied over black
    Delete(reference)
    return full


# Screen against Over Projection: most pixels agree to a byte; the worst pixel sits on a one-pixel
# edge or ring where the rasteriser takes the neighbouring texel, so it differs by up to the image's
# step across one pixel (0.08-0.15 measured). A missing, shifted or mis-scaled image differs by up
# to 1 there, so the worst pixel is bounded at WORST_ON_SCREEN as well as the percentile.
WORST_ON_SCREEN = 0.25


look_at_pixels()
shown = screen()
expected = composite_of("Colour Opacity")
inner = (slice(extent[2] + 2, extent[3] - 1), slice(extent[0] + 2, extent[1] - 1))
difference = np.abs(shown[inner] - expected[inner]).max(axis=2)
print("Colour Opacity on screen vs Over Projection: median %.4f, 99th percentile %.4f, largest %.4f"
      % (np.median(difference), np.percentile(difference, 99), difference.max()))
checks.expect(np.percentile(difference, 99) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN,
              "the screen shows the composite in the angiogram's pixels (99th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 99), difference.max()))
if args.output:
    import os
    os.makedirs(args.output, exist_ok=True)
    SaveScreenshot(os.path.join(args.output, "over_composite.png"), view, ImageResolution=[512, 512])

# A new opacity map and a new mode redraw; the pyramid is not warped again.
runs = {"pyramid": 0}
pyramid.GetClientSideObject().AddObserver("StartEvent", lambda *a: runs.__setitem__("pyramid", runs["pyramid"] + 1))
opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.0, 0.5, 0.0, 2000.0, 0.5, 0.5, 0.0]
Render(view)
after = screen()
checks.expect(np.abs(after[inner] - shown[inner]).max() > 0.1, "the opacity map change shows on screen")
display.CompositeMode = "Shaded"
Render(view)
shaded = screen()
expected = composite_of("Shaded")
difference = np.abs(shaded[inner] - expected[inner]).max(axis=2)
print("Shaded on screen vs Over Projection: 95th percentile %.4f, 99th %.4f, largest %.4f; pyramid executions %d"
      % (np.percentile(difference, 95), np.percentile(difference, 99), difference.max(), runs["pyramid"]))
# The shaded image has sharp one-pixel rings (the skin crossing the slices): a few pixels on
# their edges differ by a texel in the rasteriser; 95 % of the pixels agree to a byte or so.
checks.expect(np.percentile(difference, 95) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN,
              "the shaded composite on screen (95th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 95), difference.max()))
checks.expect(runs["pyramid"] == 0, "no re-warp for a transfer function or mode change (%d)" % runs["pyramid"])

# A plain volume (the localised CT) is composited in the view's own perspective camera: the
# screen equals Over Projection of the pyramid of that camera's P (K from the view angle, window
# centre and viewport; R, t from the view transform).
Hide(pyramid, view)
plain = Show(ct, view)
plain.SetRepresentationType("Over Composite")
ColorBy(plain, ("POINTS", "Intensity"))
plain.CompositeMode = "Colour Opacity"
plain.ScalarOpacityUnitDistance = 1.0
colours.RescaleTransferFunction(-200.0, 2000.0)
opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
Render(view)
view.CameraParallelProjection = 0
view.CameraPosition = [180.0, 640.0, 150.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraViewAngle = 24.0
camera = view.GetActiveCamera()
camera.SetWindowCenter(0.06, -0.04)
Render(view)
free = screen()  # rows = v from the bottom here; our v runs from the top
free = free[::-1]
eye = camera.GetViewTransformMatrix()
S = np.diag([1.0, -1.0, -1.0])
E = np.array([[eye.GetElement(r, c) for c in range(4)] for r in range(3)])
f = 0.5 * 512 / np.tan(np.radians(0.5 * 24.0))
K = np.array([[f, 0, 255.5 - 0.06 * 256], [0, f, 255.5 - 0.04 * 256], [0, 0, 1]])
P = K @ S @ E
table = camera_table(P)
camera_source = source_of(table)
free_pyramid = PerspectivePyramid(Input=ct, Camera=camera_source, Antialiasing="Off",
                                  VolumeEdges="Outer Sample Centres")  # the representation's defaults
reference = OverProjection(Input=free_pyramid, Mode="Colour Opacity", ColorTransferFunction=colours,
                           OpacityTransferFunction=opacity, ScalarOpacityUnitDistance=1.0)
expected, inside = view_rendering(reference)
difference = np.abs(free[inside] - expected[inside]).max(axis=2)
print("free camera on screen vs Over Projection of its pyramid: median %.4f, 95th percentile %.4f, largest %.4f"
      % (np.median(difference), np.percentile(difference, 95), difference.max()))
checks.expect(np.percentile(difference, 95) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN,
              "a plain volume is composited in the view's camera (95th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 95), difference.max()))

# CompositeVolumeEdges "Voxel Faces" ends the volume half a voxel further out: the screen is then
# Over Projection of the pyramid with the same Volume Edges.
plain.CompositeVolumeEdges = "Voxel Faces"
Render(view)
faces_screen = screen()[::-1]
faces_reference = OverProjection(Input=PerspectivePyramid(Input=ct, Camera=camera_source, Antialiasing="Off",
                                                          VolumeEdges="Voxel Faces"),
                                 Mode="Colour Opacity", ColorTransferFunction=colours,
                                 OpacityTransferFunction=opacity, ScalarOpacityUnitDistance=1.0)
faces_expected, faces_inside = view_rendering(faces_reference)
faces_difference = np.abs(faces_screen[faces_inside] - faces_expected[faces_inside]).max(axis=2)
between = np.abs(faces_screen - free).max(axis=2)
print("Voxel Faces on screen vs its pyramid's Over Projection: 95th percentile %.4f, largest %.4f; "
      "against Outer Sample Centres on screen: largest %.4f over %d pixels"
      % (np.percentile(faces_difference, 95), faces_difference.max(), between.max(), (between > 0).sum()))
checks.expect(np.percentile(faces_difference, 95) < 3.0 / 255.0 and faces_difference.max() < WORST_ON_SCREEN,
              "Voxel Faces is composited as its pyramid (95th percentile %.4f, worst %.4f)"
              % (np.percentile(faces_difference, 95), faces_difference.max()))
checks.expect(between.max() > 0.0, "the volume's edges change the picture (largest difference %.4f)" % between.max())
plain.CompositeVolumeEdges = "Outer Sample Centres"
Render(view)

# That view was made by the fused path (its rays marched through the volume, no pyramid); a mode
# that needs gradients warps the pyramid instead.
def shown_now(view):
    """The window's pixels as the last render left them (0..1): no render of its own."""
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ShouldRerenderOff()
    grab.ReadFrontBufferOn()
    grab.Update()
    shot = grab.GetOutput()
    w, h, _ = shot.GetDimensions()
    return vtk_to_numpy(shot.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3] / 255.0


class LastRender:
    """The representation's information properties: how its last free-camera view was made."""

    def GetLastRenderPath(self):
        plain.UpdatePropertyInformation()
        return plain.GetPropertyValue("LastRenderPath")

    def GetLastPixelStep(self):
        plain.UpdatePropertyInformation()
        return plain.GetPropertyValue("LastPixelStep")

    def GetLastSliceFactor(self):
        plain.UpdatePropertyInformation()
        return plain.GetPropertyValue("LastSliceFactor")


over = LastRender()
checks.expect(over.GetLastRenderPath() == 1 and over.GetLastPixelStep() == 1,
              "Colour Opacity in the view's camera is marched (path %d)" % over.GetLastRenderPath())

# Interactive renders (ParaView's InteractiveRender, what the view does while the camera is
# dragged) take the pixel step the frame budget needs; the still render that follows is full
# quality again.
# Far below any real cost, so that the coarsest sampling is needed however fast the march is (a
# 1 ms budget left a fast march at step 15 and slices 1.8 times apart).
plain.InteractiveFrameBudget = 0.01
view.CameraPosition = [181.0, 640.0, 150.0]
view.InteractiveRender()
interactive_step, interactive_slices = over.GetLastPixelStep(), over.GetLastSliceFactor()
preview = shown_now(view)
view.StillRender()
still_step, still_slices = over.GetLastPixelStep(), over.GetLastSliceFactor()
final = shown_now(view)
# The interactive frame draws its rays as texels the texture interpolates: the same picture, coarse,
# in the same place (blurred to the ray spacing, the still frame matches it best unshifted).
def blurred(image, width=16):
    kernel = np.ones(width) / width
    grey = image.mean(axis=2)
    grey = np.apply_along_axis(lambda line: np.convolve(line, kernel, "same"), 0, grey)
    return np.apply_along_axis(lambda line: np.convolve(line, kernel, "same"), 1, grey)


a, b = blurred(preview), blurred(final)
inner = (slice(20, -20), slice(20, -20))
offsets = [(dx, dy) for dx in range(-12, 13) for dy in range(-12, 13)]
misfit = [np.abs(a[inner] - np.roll(np.roll(b, dx, 1), dy, 0)[inner]).mean() for dx, dy in offsets]
best = offsets[int(np.argmin(misfit))]
print("interactive preview against the still frame: best fit shifted by %s px, mean difference %.4f"
      % (best, min(misfit)))
checks.expect(max(abs(best[0]), abs(best[1])) <= 1 and min(misfit) < 0.03,
              "the interactive preview is the still frame, coarser, in place (best shift %s px, mean difference %.4f)"
              % (best, min(misfit)))
print("interactive render at pixel step %d, slices %.2f times apart; still render at %d, %.2f"
      % (interactive_step, interactive_slices, still_step, still_slices))
checks.expect(interactive_step > 1 and still_step == 1,
              "an interactive render is coarser (step %d), the still one full (step %d)"
              % (interactive_step, still_step))
checks.expect(interactive_slices == 2.0 and still_slices == 1.0,
              "an interactive render far over its budget takes slices twice as far apart (%.2f), the still "
              "one the volume's spacing (%.2f)" % (interactive_slices, still_slices))
plain.InteractiveFrameBudget = 0.0
view.CameraPosition = [180.0, 640.0, 150.0]
view.InteractiveRender()
checks.expect(over.GetLastPixelStep() == 1 and over.GetLastSliceFactor() == 1.0,
              "a budget of 0 keeps interactive frames at full quality")
plain.InteractiveFrameBudget = 50.0

# A transfer-function edit at a still camera reads the samples the view's first edit kept (a
# still march of the same rays as the last still one keeps its samples, so an orbit keeps none):
# the screen is a fresh march's with the edited map, byte for byte. A more opaque map needs no
# sample again (its rays end sooner); a lighter one interpolates again only what the kept march,
# whose rays ended sooner, did not take.
def march_samples():
    plain.UpdatePropertyInformation()
    return plain.GetPropertyValue("LastLocalMarchSamples")


original = list(opacity.Points)


def scaled(scale):
    return [min(1.0, v * scale) if i % 4 == 1 else v for i, v in enumerate(original)]


# (the kept map, the edited one): more opaque; lighter than a kept map whose rays end early. A
# camera of its own each time: no samples are kept there yet.
cases = (("Colour Opacity", "more opaque", 1.0, 1.5), ("Colour Opacity", "lighter", 50.0, 1.0),
         ("Shaded", "Shaded, more opaque", 1.0, 1.5))
for n, (mode, name, kept_scale, edit_scale) in enumerate(cases):
    plain.CompositeMode = mode  # Shaded keeps the light of the samples it lit too
    here = [176.0 - 2.0 * n, 640.0, 150.0]
    opacity.Points = scaled(edit_scale)
    view.CameraPosition = here
    view.StillRender()  # a new view: a fresh march of the edited map, nothing kept
    fresh, fresh_samples = shown_now(view), march_samples()
    opacity.Points = scaled(kept_scale)
    view.StillRender()  # an edit at the same view: marched again, its samples kept
    kept_samples = march_samples()
    opacity.Points = scaled(edit_scale)
    view.StillRender()  # the next edit reads them
    edited, edited_samples = shown_now(view), march_samples()
    print("%s map at the same camera: %d samples interpolated again of the fresh march's %d (the kept march: %d);"
          " largest difference from the fresh march %.4f"
          % (name, edited_samples, fresh_samples, kept_samples, np.abs(edited - fresh).max()))
    checks.expect(np.array_equal(edited, fresh) and edited.max() > 0.2,
                  "an edit of the map at a still camera draws the fresh march's image (%s)" % name)
    checks.expect(fresh_samples > 0 and kept_samples > 0,
                  "a new view and its first edit are marched (%d and %d samples)" % (fresh_samples, kept_samples))
    if edit_scale > kept_scale:
        checks.expect(edited_samples == 0,
                      "a more opaque map reads every sample it needs from the view's last march (%d)"
                      % edited_samples)
    else:
        checks.expect(0 < edited_samples < 0.8 * fresh_samples and fresh_samples > kept_samples,
                      "a lighter map interpolates only the samples the last march did not take (%d of %d)"
                      % (edited_samples, fresh_samples))
plain.CompositeMode = "Colour Opacity"
opacity.Points = original

# A composite pixel step warps every second view pixel's ray: the screen is then Over Projection of
# the step-2 pyramid of the same camera, interpolated onto every pixel.
warp_time = {}
for step in (1, 2):
    plain.CompositePixelStep = step
    view.CameraPosition = [180.0 + step, 640.0, 150.0]  # a new view: the representation warps again
    start = time.perf_counter()
    Render(view)
    warp_time[step] = time.perf_counter() - start
stepped = screen()[::-1]
eye = camera.GetViewTransformMatrix()
E = np.array([[eye.GetElement(r, c) for c in range(4)] for r in range(3)])
table.GetColumnByName("ProjectionMatrix").SetTuple(0, list((K @ S @ E).ravel()))
table.Modified()
free_pyramid.PixelStep = 2
expected, inside = view_rendering(reference, margin=2)
difference = np.abs(stepped[inside] - expected[inside]).max(axis=2)
print("composite pixel step 2 on screen vs Over Projection of the step-2 pyramid: 95th percentile %.4f, largest %.4f;"
      " a new view in %.2f s (step 1: %.2f s)" % (np.percentile(difference, 95), difference.max(), warp_time[2], warp_time[1]))
checks.expect(np.percentile(difference, 95) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN,
              "the stepped composite is the step-2 pyramid's (95th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 95), difference.max()))

# The composite's antialiasing reaches its pyramid: the Gaussian at step 2, where a pixel pair
# covers most of a voxel and it blurs the volume, is Over Projection of the same Gaussian pyramid.
plain.CompositeAntialiasing = "Gaussian"
Render(view)
blurred = screen()[::-1]
free_pyramid.Antialiasing = "Gaussian"
sigma = servermanager.Fetch(free_pyramid).GetFieldData().GetArray("AntialiasingSigma").GetValue(0)
expected, _ = view_rendering(reference, margin=2)
difference = np.abs(blurred[inside] - expected[inside]).max(axis=2)
changed = np.abs(blurred[inside] - stepped[inside]).max()
print("Gaussian composite antialiasing (sigma %.3f mm): 95th percentile %.4f, largest %.4f against Over Projection; "
      "%.4f from the default" % (sigma, np.percentile(difference, 95), difference.max(), changed))
checks.expect(sigma > 0 and changed > 2.0 / 255.0, "the Gaussian acts here (sigma %.3f mm)" % sigma)
checks.expect(np.percentile(difference, 95) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN,
              "the composite takes its pyramid's antialiasing (95th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 95), difference.max()))
checks.expect(over.GetLastRenderPath() == 0, "an antialiasing that acts warps the pyramid")
plain.CompositeAntialiasing = "Off"
free_pyramid.Antialiasing = "Off"
plain.CompositePixelStep = 1
# Shaded in the view's camera is marched too, with the volume's own gradients: the screen is Over
# Projection of the camera's pyramid with the volume as its SourceVolume and the same lighting.
plain.CompositeMode = "Shaded"
plain.Ambient, plain.Diffuse, plain.Specular = 0.3, 0.7, 0.0
Render(view)
shaded_free = screen()[::-1]
checks.expect(over.GetLastRenderPath() == 1, "Shaded in the view's camera is marched (path %d)" % over.GetLastRenderPath())
free_pyramid.PixelStep = 1
shaded_reference = OverProjection(Input=free_pyramid, SourceVolume=ct, Mode="Shaded", ColorTransferFunction=colours,
                                  OpacityTransferFunction=opacity, ScalarOpacityUnitDistance=1.0,
                                  Ambient=0.3, Diffuse=0.7, Specular=0.0)
expected, inside = view_rendering(shaded_reference)
difference = np.abs(shaded_free[inside] - expected[inside]).max(axis=2)
print("Shaded in the view's camera vs Over Projection of its pyramid: median %.4f, 95th percentile %.4f"
      % (np.median(difference), np.percentile(difference, 95)))
checks.expect(np.percentile(difference, 95) < 3.0 / 255.0 and difference.max() < WORST_ON_SCREEN
              and np.abs(expected).max() > 0.1,
              "Shaded in the view's camera is the pyramid's (95th percentile %.4f, worst %.4f)"
              % (np.percentile(difference, 95), difference.max()))
plain.CompositeMode = "Colour Opacity"

# Parallel projection cannot be a pyramid: a message, nothing drawn.
view.CameraParallelProjection = 1
text = captured_messages(lambda: Render(view))
checks.expect("perspective" in text, "a parallel camera: the message says so (%r)" % text[-200:])

# A volume with a non-finite spacing, in the view's own camera: a message that says what to fix,
# nothing drawn, no crash.
view.CameraParallelProjection = 0
Hide(ct, view)
broken = image_from_array(np.linspace(0.0, 1.0, 8000).astype(np.float32), (1.0, float("nan"), 1.0),
                          name="Intensity", dimensions=(20, 20, 20))
shown = Show(source_of(broken), view)
shown.SetRepresentationType("Over Composite")
ColorBy(shown, ("POINTS", "Intensity"))
view.CameraPosition = [10.0, -100.0, 10.0]
view.CameraFocalPoint = [10.0, 10.0, 10.0]
text = captured_messages(lambda: Render(view))
checks.expect("spacing" in text and "finite" in text,
              "a volume with a NaN spacing: the message says what to fix (%r)" % text[-200:])
checks.finish()
