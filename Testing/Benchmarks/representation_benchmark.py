"""The "Over Composite" representation where a user meets it: the real head CT in a 512 x 512
render view, orbited, at the representation's defaults, beside ParaView's own "Volume"
representation ("Ray Cast Only" and "GPU Based", llvmpipe here) with the same colour and opacity
maps, in the same run. Prints per setting: a camera change (still render of a new view), a
transfer-function change (still render after an opacity edit), an interactive render (what
ParaView does while the camera is dragged: the first frame of a drag, after a still one), a drag
frame (the median of frames 5 to 8 of a drag of back-to-back interactive renders, once a frame
budget has adapted), and the image's difference from ParaView's GPU mapper
(its most accurate image here) at the same cameras: RMS and 99th percentile over the pixels,
0..1 per channel.

Run: scripts/with-xvfb pvpython Testing/Benchmarks/representation_benchmark.py [--views N]
     (or ./run bench)
"""
import os
import sys
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import black_view, centred_head_ct_image, source_of, view_pixels, write_png  # noqa: E402

from paraview.simple import *  # noqa: E402

parser = benchmark_parser("(accepted for ./run bench; this benchmark always renders)")
parser.add_argument("--views", type=int, default=6, help="camera positions of the orbit")
parser.add_argument("--images", help="write each setting's first view here as PNG (to judge slice rings by eye)")
args = parse_and_load_plugin(parser, globals())
SIZE = 512

image, hu, spacing = centred_head_ct_image()
volume = source_of(image)

LO, HI = -1000.0, 2000.0
POINTS = [LO, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 1000.0, 0.05, 0.5, 0.0, HI, 0.3, 0.5, 0.0]
EDITED = [LO, 0.0, 0.5, 0.0, 300.0, 0.006, 0.5, 0.0, 1000.0, 0.08, 0.5, 0.0, HI, 0.3, 0.5, 0.0]


def cameras():
    """An orbit around the head at 700 mm, the view angle ParaView uses by default."""
    for i in range(args.views):
        a = 2.0 * np.pi * (i + 0.5) / args.views
        yield [700.0 * np.sin(a), -700.0 * np.cos(a), 120.0 * np.sin(3 * a)]


def grab(view):
    return view_pixels(view)[:, :, :3] / 255.0


def run(representation, mode=None, settings=None):
    """(camera-change ms, transfer-function ms, interactive ms, drag-frame ms, images) for one display
    setting."""
    view = black_view(SIZE)
    display = Show(volume, view)
    display.SetRepresentationType(representation)
    ColorBy(display, ("POINTS", "ImageScalars"))
    ctf = GetColorTransferFunction("ImageScalars")
    ctf.ApplyPreset("Black-Body Radiation", True)
    ctf.RescaleTransferFunction(LO, HI)
    otf = GetOpacityTransferFunction("ImageScalars")
    otf.Points = POINTS
    display.ScalarOpacityUnitDistance = 1.0
    display.Shade = 0
    if mode:
        display.VolumeRenderingMode = mode
    for name, value in (settings or {}).items():
        setattr(display, name, value)
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelProjection = 0
    view.CameraPosition = [0.0, -700.0, 0.0]
    Render(view)
    view.GetActiveCamera().SetClippingRange(100.0, 1500.0)
    changes, edits, interactive, drags, images = [], [], [], [], []
    for position in cameras():
        view.CameraPosition = position
        t = time.perf_counter()
        view.StillRender()
        changes.append(time.perf_counter() - t)
        images.append(grab(view))
        otf.Points = EDITED if len(edits) % 2 == 0 else POINTS
        t = time.perf_counter()
        view.StillRender()
        edits.append(time.perf_counter() - t)
        otf.Points = POINTS
        view.StillRender()
        view.CameraPosition = [position[0] * 1.01, position[1] * 1.01, position[2] + 5.0]
        t = time.perf_counter()
        view.InteractiveRender()
        interactive.append(time.perf_counter() - t)
        # A drag: interactive frames back to back, the camera turning a little each time; the
        # last four count (by then a frame budget has had frames to adapt to).
        frames = []
        for d in range(1, 9):
            turn = np.radians(0.5 * d)
            c, s = np.cos(turn), np.sin(turn)
            view.CameraPosition = [c * position[0] - s * position[1], s * position[0] + c * position[1],
                                   position[2]]
            t = time.perf_counter()
            view.InteractiveRender()
            frames.append(time.perf_counter() - t)
        drags.extend(frames[-4:])
        view.CameraPosition = position
    Delete(display)
    Delete(view)
    print("  %s%s: camera changes %s ms" % (representation, " " + mode if mode else "",
                                           " ".join("%.0f" % (1e3 * c) for c in changes)))
    return (1e3 * np.median(changes), 1e3 * np.median(edits), 1e3 * np.median(interactive),
            1e3 * np.median(drags), images)


def difference(images, reference):
    d = np.concatenate([np.abs(a - b).max(axis=2).ravel() for a, b in zip(images, reference)])
    return np.sqrt((d ** 2).mean()), np.percentile(d, 99)


print("Over Composite in a %d x %d render view, real head CT %s voxels, %d views, %d threads"
      % (SIZE, SIZE, "x".join(map(str, hu.shape[::-1])), args.views, os.cpu_count()))
gpu = run("Volume", "GPU Based")
rows = [
    ("ParaView Volume, Ray Cast Only", run("Volume", "Ray Cast Only")),
    ("ParaView Volume, GPU Based (llvmpipe)", gpu),
    ("Over Composite, defaults", run("Over Composite")),
    ("Over Composite, Composite Pixel Step 2", run("Over Composite", settings={"CompositePixelStep": 2})),
    ("Over Composite, Supersampled (pyramid path)",
     run("Over Composite", settings={"CompositeAntialiasing": "Supersampled"})),
    ("Over Composite, Shaded (vs unshaded GPU)", run("Over Composite", settings={"CompositeMode": "Shaded"})),
]
print("%-42s %14s %14s %14s %14s %10s %10s" % ("setting", "camera change", "TF change", "interactive",
                                               "drag frame", "RMS vs GPU", "p99 vs GPU"))
raycast = rows[0][1]
for name, (change, edit, interactive, drag, images) in rows:
    rms, p99 = difference(images, gpu[4])
    if args.images:
        os.makedirs(args.images, exist_ok=True)
        file = "".join(c if c.isalnum() else "_" for c in name.lower()).strip("_") + ".png"
        write_png(os.path.join(args.images, file), (np.clip(images[0], 0, 1) * 255).astype(np.uint8)[::-1])
    print("%-42s %11.0f ms %11.0f ms %11.0f ms %11.0f ms %10.4f %10.4f"
          % (name, change, edit, interactive, drag, rms, p99))
ours = rows[2][1]
print("\nOver Composite defaults against Ray Cast Only: camera change %.1fx, transfer-function change %.1fx, "
      "interactive %.1fx, drag frame %.1fx faster"
      % (raycast[0] / ours[0], raycast[1] / ours[1], raycast[2] / ours[2], raycast[3] / ours[3]))
