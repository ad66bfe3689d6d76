"""The "Over Composite" representation where a user meets it: the real head CT in a 512 x 512
render view, orbited, at the representation's defaults, beside ParaView's own "Volume"
representation ("Ray Cast Only" and "GPU Based", llvmpipe here) with the same colour and opacity
maps, in the same run. Prints per setting: a camera change (still render of a new view), a
transfer-function change (still render after an opacity edit, after the screenshot of the view:
a render of the same view), the first opacity edit of a new view with nothing between, an
interactive render (what
ParaView does while the camera is dragged: the first frame of a drag, after a still one), a drag
frame (the median of frames 5 to 8 of a drag of back-to-back interactive renders, once a frame
budget has adapted), the memory the setting's rendering holds (the most resident memory while it is
shown, above the process's before it), and the image's difference from ParaView's GPU mapper
(its most accurate image here) and from the double-precision reference (Support/volume_reference.py:
the emission-absorption integral of the same maps along each pixel's ray in numpy float64, at 0.5 mm
steps) at the same cameras: RMS and 99th percentile over the pixels, 0..1 per channel (the largest
channel's difference).

ParaView's "Ray Cast Only" lowers its image sampling after interactive renders and keeps it low for
the still renders that follow (its camera changes after the first view take a tenth of the first);
it is also run in a fresh view with still renders only, its full quality, for a comparison at its
best error.

Run: scripts/with-xvfb pvpython Testing/Benchmarks/representation_benchmark.py [--views N]
     [--reference-cache DIR] (or ./run bench)
"""
import os
import resource
import sys
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import black_view, centred_head_ct_image, source_of, view_pixels, write_png  # noqa: E402

from paraview.simple import *  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "Testing", "Benchmarks", "Support"))
import volume_reference  # noqa: E402

parser = benchmark_parser("(accepted for ./run bench; this benchmark always renders)")
parser.add_argument("--views", type=int, default=6, help="camera positions of the orbit")
parser.add_argument("--images", help="write each setting's first view here as PNG (to judge slice rings by eye)")
parser.add_argument("--reference-cache", help="keep the reference images here and reuse them (they take a minute or two)")
parser.add_argument("--reference-step", type=float, default=0.5, help="the reference's step along the rays, mm")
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


def show(representation, mode=None, settings=None):
    """A fresh 512 x 512 view showing the head with the benchmark's maps, camera at the start."""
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
    return view, display, otf


def resident_mb():
    """The process's resident memory now, MB (Linux)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2.0 ** 20


class Memory:
    """The most resident memory seen while a setting is shown, above what the process held before
    it: what its rendering holds on top of the volume and ParaView (memory an earlier setting
    freed and the allocator kept is counted there, not again here)."""

    def __init__(self):
        self.before = resident_mb()
        self.most = self.before

    def sample(self):
        self.most = max(self.most, resident_mb())

    def added(self):
        return self.most - self.before


def still_at(view, position):
    """(seconds, image) of a still render with the camera moved to `position`."""
    view.CameraPosition = position
    t = time.perf_counter()
    view.StillRender()
    return time.perf_counter() - t, grab(view)


def run(representation, mode=None, settings=None):
    """(camera-change ms, transfer-function ms, interactive ms, drag-frame ms, images, cameras) for
    one display setting."""
    memory = Memory()
    view, display, otf = show(representation, mode, settings)
    changes, edits, firsts, interactive, drags, images, views = [], [], [], [], [], [], []
    for position in cameras():
        seconds, shot = still_at(view, position)
        memory.sample()
        changes.append(seconds)
        images.append(shot)
        c = view.GetActiveCamera()
        views.append((c.GetPosition(), c.GetFocalPoint(), c.GetViewUp(), c.GetViewAngle()))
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
        memory.sample()
        # The first edit of a new view with nothing between (no screenshot, which renders the
        # same view once more).
        view.CameraPosition = [position[0], position[1], position[2] + 10.0]
        view.StillRender()
        otf.Points = EDITED
        t = time.perf_counter()
        view.StillRender()
        firsts.append(time.perf_counter() - t)
        otf.Points = POINTS
        view.CameraPosition = position
    Delete(display)
    Delete(view)
    print("  %s%s: camera changes %s ms" % (representation, " " + mode if mode else "",
                                           " ".join("%.0f" % (1e3 * c) for c in changes)))
    return (1e3 * np.median(changes), 1e3 * np.median(edits), 1e3 * np.median(interactive),
            1e3 * np.median(drags), images, views, memory.added(), 1e3 * np.median(firsts))


def still_only(representation, mode=None):
    """(camera-change ms, images) of still renders only, in a fresh view after one still render to
    warm it: ParaView's full quality for a mapper that adapts to interactive renders."""
    memory = Memory()
    view, display, otf = show(representation, mode)
    changes, images = [], []
    for position in cameras():
        seconds, shot = still_at(view, position)
        memory.sample()
        changes.append(seconds)
        images.append(shot)
    Delete(display)
    Delete(view)
    print("  %s%s, still renders only: camera changes %s ms" % (
        representation, " " + mode if mode else "", " ".join("%.0f" % (1e3 * c) for c in changes)))
    return 1e3 * np.median(changes), images, memory.added()


def references(views):
    """The double-precision reference of each view, and the RMS of its change from half the steps
    on the first view (about its own error); cached by the cameras and the step."""
    ctf = GetColorTransferFunction("ImageScalars").GetClientSideObject()
    table = []
    for k in range(4096):
        rgb = [0.0, 0.0, 0.0]
        ctf.GetColor(LO + (HI - LO) * k / 4095.0, rgb)
        table.append(rgb)
    opacity = [POINTS[i] for i in range(len(POINTS)) if i % 4 in (0, 1)]
    key = np.array([args.reference_step] + [x for v in views for part in v for x in np.ravel(part)])
    cache = os.path.join(args.reference_cache, "representation_reference.npz") if args.reference_cache else None
    if cache and os.path.exists(cache):
        stored = np.load(cache)
        if stored["key"].shape == key.shape and np.allclose(stored["key"], key):
            return list(stored["images"]), float(stored["own"])
    t = time.perf_counter()
    origin = image.GetOrigin()
    out, own = [], 0.0
    for i, v in enumerate(views):
        render = volume_reference.convergence if i == 0 else volume_reference.render
        result = render(hu, spacing, origin, v, (SIZE, SIZE), table, (LO, HI), opacity, 1.0,
                        args.reference_step)
        if i == 0:
            result, own = result
        out.append(result)
    print("  reference: %d views at %.2f mm steps in %.0f s" % (len(views), args.reference_step,
                                                              time.perf_counter() - t))
    if cache:
        os.makedirs(args.reference_cache, exist_ok=True)
        np.savez_compressed(cache, key=key, images=np.array(out), own=own)
    return out, own


def difference(images, reference):
    d = np.concatenate([np.abs(a - b).max(axis=2).ravel() for a, b in zip(images, reference)])
    return np.sqrt((d ** 2).mean()), np.percentile(d, 99)


print("Over Composite in a %d x %d render view, real head CT %s voxels, %d views, %d threads"
      % (SIZE, SIZE, "x".join(map(str, hu.shape[::-1])), args.views, os.cpu_count()))
gpu = run("Volume", "GPU Based")
full = still_only("Volume", "Ray Cast Only")
rows = [
    ("ParaView Volume, Ray Cast Only", run("Volume", "Ray Cast Only")),
    ("ParaView Ray Cast Only, still renders only",
     (full[0], np.nan, np.nan, np.nan, full[1], None, full[2], np.nan)),
    ("ParaView Volume, GPU Based (llvmpipe)", gpu),
    ("Over Composite, defaults", run("Over Composite")),
    ("Over Composite, Composite Pixel Step 2", run("Over Composite", settings={"CompositePixelStep": 2})),
    ("Over Composite, Supersampled (pyramid path)",
     run("Over Composite", settings={"CompositeAntialiasing": "Supersampled"})),
    ("Over Composite, Shaded (vs unshaded GPU)", run("Over Composite", settings={"CompositeMode": "Shaded"})),
]
reference, own = references(gpu[5])
print("\nThe reference's own error (RMS change from %.2f to %.2f mm steps, first view): %.4f"
      % (2 * args.reference_step, args.reference_step, own))
print("%-42s %14s %14s %14s %14s %14s %10s %10s %10s %9s"
      % ("setting", "camera change", "TF change", "first TF edit", "interactive", "drag frame", "RMS vs ref",
         "p99 vs ref", "RMS vs GPU", "memory"))
raycast = rows[0][1]
for name, (change, edit, interactive, drag, images, _, added, first) in rows:
    rms, p99 = difference(images, reference)
    gpu_rms, _ = difference(images, gpu[4])
    if args.images:
        os.makedirs(args.images, exist_ok=True)
        file = "".join(c if c.isalnum() else "_" for c in name.lower()).strip("_") + ".png"
        write_png(os.path.join(args.images, file), (np.clip(images[0], 0, 1) * 255).astype(np.uint8)[::-1])
    print("%-42s %11.0f ms %11.0f ms %11.0f ms %11.0f ms %11.0f ms %10.4f %10.4f %10.4f %6.0f MB"
          % (name, change, edit, first, interactive, drag, rms, p99, gpu_rms, added))
ours = rows[3][1]
print("\nOver Composite defaults against Ray Cast Only: camera change %.1fx, transfer-function change %.1fx, "
      "interactive %.1fx, drag frame %.1fx faster"
      % (raycast[0] / ours[0], raycast[1] / ours[1], raycast[2] / ours[2], raycast[3] / ours[3]))
print("Over Composite defaults against Ray Cast Only's still renders (its full quality): camera change %.1fx faster"
      % (full[0] / ours[0]))
print("memory: the most resident memory while each setting was shown, above the process's before it; "
      "the whole run's peak %.0f MB" % (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0))
