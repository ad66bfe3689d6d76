"""The phantom renders in ParaView under Xvfb: a volume rendering of the CT whose head sits where
the frame's pose puts it, and an angiogram shown as an image, both written as PNG."""
import math
import os

import numpy as np

import af_test_support
from af_test_support import Checks, load_plugin, matrix, parse_args

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
os.makedirs(args.output, exist_ok=True)


def read_png(path):
    return af_test_support.read_png(path)[::-1]  # rows from the top, as the screen shows them


phantom = StereotacticPhantom(GenerateAngiograms=1, AngiogramDimensions=[256, 256],
                              DetectorPixelSpacing=0.8, DetectorSubsamples=2,
                              FrameTranslation=[20.0, 0.0, 0.0], FrameRotation=[0.0, 0.0, 0.0])
view = CreateRenderView()
view.ViewSize = [512, 512]
view.OrientationAxesVisibility = 0
view.Background = [0.0, 0.0, 0.0]
view.UseColorPaletteForBackground = 0

display = Show(OutputPort(phantom, 0), view)
display.SetRepresentationType("Volume")
ColorBy(display, ("POINTS", "Intensity"))
lut = GetColorTransferFunction("Intensity")
lut.RGBPoints = [-1000, 0, 0, 0, 0, 0.8, 0.5, 0.4, 400, 1, 0.9, 0.8, 2200, 1, 1, 1]
pwf = GetOpacityTransferFunction("Intensity")
pwf.Points = [-1000, 0, 0.5, 0, -200, 0, 0.5, 0, 300, 0.15, 0.5, 0, 2200, 0.9, 0.5, 0]

# Look from the front (anterior, -y in LPS) at the scanner origin, superior up.
view.CameraPosition = [0.0, -900.0, 0.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraViewAngle = 20.0
Render(view)
volume_png = os.path.join(args.output, "phantom_volume.png")
SaveScreenshot(volume_png, view, ImageResolution=[512, 512])
pixels = read_png(volume_png).astype(float)
brightness = pixels[..., :3].sum(axis=2)
checks.expect(brightness.max() > 150, "the volume rendering is not blank")
corners = [brightness[:20, :20], brightness[:20, -20:], brightness[-20:, :20], brightness[-20:, -20:]]
checks.expect(all(c.max() == 0 for c in corners), "the corners show the background")

# The head centre (frame (0, 4, 6)) is 20 mm toward the patient's left (+x) in the scanner. Seen
# from the front, the patient's left is on the viewer's right: the head's image must be shifted right.
lit = brightness > 30
columns = np.nonzero(lit.any(axis=0))[0]
centre_column = 0.5 * (columns.min() + columns.max())
pixels_per_mm = 512 / (2 * 900 * math.tan(math.radians(10)))
expected_column = 255.5 + 20.0 * pixels_per_mm
checks.near(centre_column, expected_column, 12.0, "the head's image centre column")

# An angiogram as an image: the PA left-eye view, superior at the top of the screen.
angiogram = OutputPort(phantom, 1)
image_view = CreateRenderView()
image_view.ViewSize = [512, 512]
image_view.OrientationAxesVisibility = 0
image_view.InteractionMode = "2D"
image_display = Show(angiogram, image_view)
image_display.SetRepresentationType("Slice")
ColorBy(image_display, ("POINTS", "Unsubtracted"))
gray = GetColorTransferFunction("Unsubtracted")
gray.ApplyPreset("Grayscale", True)
gray.RescaleTransferFunction(0.0, 8.0)
# Rows (v) grow downwards in the stored image: look from -z with +y down the screen.
image_view.CameraPosition = [127.5, 127.5, -1000.0]
image_view.CameraFocalPoint = [127.5, 127.5, 0.0]
image_view.CameraViewUp = [0.0, -1.0, 0.0]
image_view.CameraParallelProjection = 1
image_view.CameraParallelScale = 128.0
Render(image_view)
angiogram_png = os.path.join(args.output, "phantom_angiogram_PA_Left.png")
SaveScreenshot(angiogram_png, image_view, ImageResolution=[512, 512])
shown = read_png(angiogram_png)[..., :3].astype(float).sum(axis=2)

# Pellets are the darkest-in-attenuation (brightest) spots: check one lands where P puts it.
image = servermanager.Fetch(phantom, idx=1)
P = matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
x = P @ np.array([50.0, -120.0, 50.0, 1.0])  # pellet PA-A3 (anterior plate)
u, v = x[0] / x[2], x[1] / x[2]
# Screen pixel of image point (u, v): 2 screen pixels per image pixel, v downwards.
su, sv = int(round(2 * u + 0.5)), int(round(2 * v + 0.5))
peak = shown[sv - 2:sv + 3, su - 2:su + 3].max()
ring = np.concatenate([shown[sv - 12:sv - 8, su - 12:su + 13].ravel(), shown[sv + 9:sv + 13, su - 12:su + 13].ravel()])
print("pellet PA-A3 at screen (%d, %d): peak %.0f, surroundings %.0f" % (su, sv, peak, np.median(ring)))
checks.expect(peak > np.median(ring) + 30, "pellet PA-A3 appears at its projection on screen")

checks.finish()
