"""What a user first sees of a volume shown as "Over Composite" in a render view: no opaque square
and no error, wherever the camera stands.

- Solid Color (no array chosen to colour by): the volume is composited with grey and opacity ramps
  over its range, with a warning that says so once. Oracles: every pixel outside the screen
  footprint of the volume's box (its 12 face triangles projected by the view's own camera matrix,
  vtkCamera's composite projection) is the background exactly, and the image equals ParaView's
  "Volume" representation given those ramps (GPU ray caster, llvmpipe), to a bound that an opaque
  square, a black one or none at all would break.
- A camera inside the volume (ParaView's camera before its first reset, and one flown into the
  head) or beside it: the part in front of the near clipping plane is composited, without an
  error, and equals ParaView's "Volume" representation from the same camera, which clips there
  too; a mode that needs the warped pyramid (Gradient) draws too. A camera looking away from the
  volume draws nothing and says nothing.
"""
import numpy as np

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import view_pixels

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
SIZE = 256
# A blue no grey of the maps equals (the brain, 35 HU, is a grey of 0.32 under the ramps).
BACKGROUND = np.array([0.1, 0.2, 0.6])

phantom = StereotacticPhantom(Modality="CT", GenerateAngiograms=0, SliceDimensions=[128, 128],
                              PixelSpacing=[2.0, 2.0], NumberOfSlices=40, SliceSpacing=3.0,
                              SliceThickness=3.0)
volume = OutputPort(phantom, 0)
phantom.UpdatePipeline()
information = volume.GetDataInformation()
bounds = information.GetBounds()
low, high = volume.PointData["Intensity"].GetRange()
SPACING = np.array(servermanager.Fetch(phantom, idx=0).GetSpacing())
print("phantom CT bounds", [round(b, 1) for b in bounds], "range", low, high)


def grey_view():
    view = CreateRenderView()
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = list(BACKGROUND)
    return view


def screen(view):
    return view_pixels(view)[:, :, :3] / 255.0


def footprint(view):
    """The pixels (row 0 at the bottom) the volume's box covers in the view's camera: its cells'
    outer faces (half a voxel beyond the bounds) projected by vtkCamera's own matrix."""
    camera = view.GetActiveCamera()
    M = camera.GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0)
    M = np.array([[M.GetElement(r, c) for c in range(4)] for r in range(4)])
    half = 0.5 * SPACING
    lo = np.array(bounds[0::2]) - half
    hi = np.array(bounds[1::2]) + half
    corners = np.array([[(hi if c >> a & 1 else lo)[a] for a in range(3)] for c in range(8)])
    h = (M @ np.c_[corners, np.ones(8)].T).T
    if (h[:, 3] <= 0).any():
        return np.ones((SIZE, SIZE), bool)  # the camera is beside or inside the box
    xy = (h[:, :2] / h[:, 3:4] + 1.0) * 0.5 * SIZE - 0.5
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    mask = np.zeros((SIZE, SIZE), bool)
    faces = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    for f in faces:
        for tri in ((f[0], f[1], f[2]), (f[0], f[2], f[3])):
            (ax, ay), (bx, by), (cx, cy) = xy[list(tri)]
            d1 = (x - bx) * (ay - by) - (ax - bx) * (y - by)
            d2 = (x - cx) * (by - cy) - (bx - cx) * (y - cy)
            d3 = (x - ax) * (cy - ay) - (cx - ax) * (y - ay)
            mask |= ~(((d1 < 0) | (d2 < 0) | (d3 < 0)) & ((d1 > 0) | (d2 > 0) | (d3 > 0)))
    return mask


def grown(mask, pixels):
    out = mask.copy()
    for _ in range(pixels):
        out[1:] |= out[:-1]
        out[:-1] |= out[1:]
        out[:, 1:] |= out[:, :-1]
        out[:, :-1] |= out[:, 1:]
    return out


def ramps():
    """Grey and opacity ramps over the data's range: what Over Composite uses with Solid Color."""
    colours = GetColorTransferFunction("Intensity")
    colours.RGBPoints = [low, 0.0, 0.0, 0.0, high, 1.0, 1.0, 1.0]
    colours.ColorSpace = "RGB"
    opacity = GetOpacityTransferFunction("Intensity")
    opacity.Points = [low, 0.0, 0.5, 0.0, high, 1.0, 0.5, 0.0]
    return colours, opacity


def paraview_volume(place_camera, unit_distance):
    """ParaView's own Volume representation of the CT with the ramps, from the camera place_camera
    sets: the reference image."""
    view = grey_view()
    display = Show(volume, view)
    display.SetRepresentationType("Volume")
    ColorBy(display, ("POINTS", "Intensity"))
    ramps()
    display.ScalarOpacityUnitDistance = unit_distance
    display.Shade = 0
    display.VolumeRenderingMode = "GPU Based"
    place_camera(view)
    view.StillRender()
    image = screen(view)
    Delete(display)
    Delete(view)
    return image


def compare(name, shown, reference, bound_rms, bound_p99):
    d = np.abs(shown - reference).max(axis=2)
    rms, p99 = np.sqrt((d ** 2).mean()), np.percentile(d, 99)
    print("%s: against ParaView's Volume RMS %.4f, 99th percentile %.4f" % (name, rms, p99))
    checks.expect(rms < bound_rms and p99 < bound_p99,
                  "%s: the image is ParaView's Volume rendering's (RMS %.4f < %g, p99 %.4f < %g)"
                  % (name, rms, bound_rms, p99, bound_p99))


# Bounds on the difference from ParaView's Volume: measured 0.01-0.02 RMS where both render the
# same thing (sampling differs); an opaque square, a black one or a missing image differs by 0.2
# or more over the footprint.
RMS, P99 = 0.04, 0.2

# 1. Solid Color, ParaView's reset camera: the volume with the default ramps, a warning once.
view = grey_view()
display = Show(volume, view)
display.SetRepresentationType("Over Composite")
ColorBy(display, None)
unit_distance = display.ScalarOpacityUnitDistance
text = captured_messages(lambda: (Render(view), view.StillRender()))
shown = screen(view)
print("Solid Color messages: %r" % text[-400:])
checks.expect("Solid Color" in text and "grey" in text and text.count("Solid Color") == 1,
              "Solid Color: a warning says the ramps are used, once (%r)" % text[-300:])
checks.expect("ERROR" not in text, "Solid Color: no error (%r)" % text[-300:])
camera = [view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp, view.CameraViewAngle]
inside = footprint(view)
outside = ~grown(inside, 2)
checks.expect(outside.sum() > 0.2 * SIZE * SIZE, "the reset camera leaves background around the volume")
worst_outside = np.abs(shown[outside] - BACKGROUND).max()
checks.expect(worst_outside < 1.0 / 255.0,
              "Solid Color: every pixel outside the volume's footprint is the background (worst %.4f)"
              % worst_outside)


def reset_camera(v):
    v.CameraPosition, v.CameraFocalPoint, v.CameraViewUp, v.CameraViewAngle = camera


compare("Solid Color", shown, paraview_volume(reset_camera, unit_distance), RMS, P99)
checks.expect(np.abs(shown[inside] - BACKGROUND).max() > 0.2, "Solid Color: the volume shows")

# A volume never coloured (ParaView's Wavelet, values 37 to 277 everywhere in its box, shown as
# Outline and then as Over Composite): its box is the grey ramp's, as ParaView's Volume shows it
# with those ramps, not the dark, nearly opaque box of VTK's default maps (0 to 1024).
wavelet = Wavelet()
wavelet_view = grey_view()
shown_wavelet = Show(wavelet, wavelet_view)
checks.expect(shown_wavelet.ColorArrayName[1] == "", "the Wavelet is shown with Solid Color")
shown_wavelet.SetRepresentationType("Over Composite")
text = captured_messages(lambda: Render(wavelet_view))
checks.expect("Solid Color" in text and "ERROR" not in text, "the Wavelet in Solid Color: the warning, no error")
wavelet_camera = [wavelet_view.CameraPosition, wavelet_view.CameraFocalPoint, wavelet_view.CameraViewUp]
wavelet_image = screen(wavelet_view)
wavelet_distance = shown_wavelet.ScalarOpacityUnitDistance
Delete(shown_wavelet)
Delete(wavelet_view)
w_low, w_high = wavelet.PointData["RTData"].GetRange()
reference_view = grey_view()
reference = Show(wavelet, reference_view)
reference.SetRepresentationType("Volume")
ColorBy(reference, ("POINTS", "RTData"))
GetColorTransferFunction("RTData").RGBPoints = [w_low, 0.0, 0.0, 0.0, w_high, 1.0, 1.0, 1.0]
GetColorTransferFunction("RTData").ColorSpace = "RGB"
GetOpacityTransferFunction("RTData").Points = [w_low, 0.0, 0.5, 0.0, w_high, 1.0, 0.5, 0.0]
reference.ScalarOpacityUnitDistance = wavelet_distance
reference.VolumeRenderingMode = "GPU Based"
reference_view.CameraPosition, reference_view.CameraFocalPoint, reference_view.CameraViewUp = wavelet_camera
reference_view.StillRender()
compare("Wavelet in Solid Color", wavelet_image, screen(reference_view), RMS, P99)
Delete(reference)
Delete(reference_view)

# Choosing an array to colour by takes the colour map editor's maps, and the warning is not repeated.
ColorBy(display, ("POINTS", "Intensity"))
ramps()
text = captured_messages(lambda: view.StillRender())
checks.expect("Solid Color" not in text and "ERROR" not in text, "colouring by Intensity: no message (%r)" % text[-200:])
compare("Coloured by Intensity", screen(view), paraview_volume(reset_camera, unit_distance), RMS, P99)
Delete(display)
Delete(view)

# 2. ParaView's camera before its first reset (what a new view has): inside this volume.
view = grey_view()
display = Show(volume, view)
display.SetRepresentationType("Over Composite")
ColorBy(display, ("POINTS", "Intensity"))
ramps()
display.ScalarOpacityUnitDistance = unit_distance
first = [list(view.CameraPosition), list(view.CameraFocalPoint), list(view.CameraViewUp), view.CameraViewAngle]
checks.expect(all(bounds[2 * a] < first[0][a] < bounds[2 * a + 1] for a in range(3)),
              "ParaView's first camera %s lies inside the volume" % first[0])
text = captured_messages(lambda: view.StillRender())
print("first view messages: %r" % text[-300:])
checks.expect("ERROR" not in text and "behind" not in text,
              "ParaView's first view: no error (%r)" % text[-300:])


def first_camera(v):
    v.CameraPosition, v.CameraFocalPoint, v.CameraViewUp, v.CameraViewAngle = first


shown = screen(view)
checks.expect(np.abs(shown - BACKGROUND).max() > 0.2, "the first view shows the part in front of the camera")
compare("ParaView's first camera (inside)", shown, paraview_volume(first_camera, unit_distance), RMS, P99)

# 3. A camera flown into the head, looking across it at an angle, and one just beside its box
# (the near plane cuts a corner off): the part in front of the camera.
centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2])
places = {
    "inside the head": (centre + [20.0, -30.0, 10.0], centre + [60.0, 80.0, -20.0]),
    "beside the box": (np.array([bounds[1] + 5.0, bounds[2] + 30.0, centre[2]]), centre + [-40.0, 20.0, 0.0]),
}
for name, (position, focal) in places.items():
    def place(v, position=position, focal=focal):
        v.CameraPosition, v.CameraFocalPoint, v.CameraViewUp, v.CameraViewAngle = \
            list(position), list(focal), [0.0, 0.0, 1.0], 30.0
    place(view)
    text = captured_messages(lambda: view.StillRender())
    checks.expect("ERROR" not in text, "%s: no error (%r)" % (name, text[-300:]))
    shown = screen(view)
    checks.expect(np.abs(shown - BACKGROUND).max() > 0.2, "%s: the part in front of the camera shows" % name)
    compare(name, shown, paraview_volume(place, unit_distance), RMS, P99)

# 4. A mode that needs the warped pyramid, inside the head: the cut pyramid is warped and drawn.
position, focal = places["inside the head"]
view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = list(position), list(focal), [0.0, 0.0, 1.0]
display.CompositeMode = "Gradient"
text = captured_messages(lambda: view.StillRender())
display.UpdatePropertyInformation()
path = display.GetPropertyValue("LastRenderPath")
checks.expect("ERROR" not in text and path == 0 and np.abs(screen(view) - BACKGROUND).max() > 0.2,
              "Gradient inside the head: the cut pyramid is warped and drawn (path %d, %r)" % (path, text[-200:]))
display.CompositeMode = "Colour Opacity"

# 5. Looking away from the volume: nothing to draw, nothing said.
view.CameraPosition = [bounds[1] + 50.0, centre[1], centre[2]]
view.CameraFocalPoint = [bounds[1] + 500.0, centre[1], centre[2]]
text = captured_messages(lambda: view.StillRender())
checks.expect("ERROR" not in text, "looking away: no error (%r)" % text[-200:])
checks.expect(np.abs(screen(view) - BACKGROUND).max() < 1.0 / 255.0, "looking away: only the background")
checks.finish()
