"""Angiogram Camera: time per camera and error against the truth for 8 and 16 markers, three noise
levels and each camera model, beside OpenCV (solvePnP, calibrateCamera) on the same trials in the
same run (OpenCV runs in Debian's python3 through Support/opencv_camera.py; install python3-opencv).

Run: pvpython Testing/Benchmarks/camera_benchmark.py   (or ./run bench)
Errors: source position against the truth (RMS, mm) and the reprojection of held-out points inside
the head (RMS, px), which is what rendering in the recovered geometry depends on.

A second table fits randomised C-arm scenes (8-30 markers on two plates, 0.1-1 px noise, narrow and
wide cones, nearly flat plates; square pixels, and a detector with pixels 4% taller) with Automatic,
Pinhole and Projective, and prints each one's mean held-out error over the true model's.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, field_matrix, pellets_from_truth  # noqa: E402
from af_measure import labelled_point_source as point_set, rotation_xyz as rotation  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402

parser = benchmark_parser("accepted for ./run bench; nothing here renders")
parser.add_argument("--trials", type=int, default=100)
parser.add_argument("--scenes", type=int, default=200, help="randomised C-arm scenes for the model-choice table")
args = parse_and_load_plugin(parser, globals())

phantom = StereotacticPhantom(Modality="CT", SliceDimensions=[64, 64], NumberOfSlices=8)
image = servermanager.Fetch(phantom, idx=1)
fd = image.GetFieldData()
P = field_matrix(fd, "ProjectionMatrix", 3, 4)
source = np.array([fd.GetArray("SourcePosition").GetComponent(0, c) for c in range(3)])
K = np.array([[fd.GetArray("FocalLengthPixels").GetComponent(0, 0), 0, fd.GetArray("PiercingPoint").GetComponent(0, 0)],
              [0, fd.GetArray("FocalLengthPixels").GetComponent(0, 1), fd.GetArray("PiercingPoint").GetComponent(0, 1)],
              [0, 0, 1]])
pa = [v for k, v in sorted(pellets_from_truth(servermanager.Fetch(phantom, idx=5)).items()) if k.startswith("PA")]
# 16 markers: the phantom's 8 PA pellets and 8 more on the same plates (a 4 x 2 grid per plate).
extra = [np.array([x, p[1], z]) for p in pa[:1] + pa[4:5] for x in (-25.0, 25.0) for z in (-25.0, 25.0)]
marker_sets = {8: pa, 16: pa + extra}
held_out = np.array([[10.0, 5.0, -20.0], [-40.0, 30.0, 25.0], [35.0, -50.0, 10.0], [0.0, 0.0, 0.0]])


def project(points):
    h = np.c_[points, np.ones(len(points))] @ P.T
    return h[:, :2] / h[:, 2:]


rng = np.random.default_rng(7)
rows = []
opencv_ok = subprocess.run(["/usr/bin/python3", "-c", "import cv2"], capture_output=True).returncode == 0
for count, markers in marker_sets.items():
    markers = np.array(markers)
    labels = ["M%02d" % i for i in range(count)]
    exact = project(markers)
    for noise in (0.1, 0.3, 1.0):
        trials = [exact + rng.normal(0, noise, exact.shape) for _ in range(args.trials)]
        for model in ("Known Intrinsics", "Pinhole", "Projective", "Automatic"):
            camera = AngiogramCamera(Input=point_set(markers, labels), Markers=point_set(np.c_[trials[0], np.zeros(count)], labels),
                                     Angiogram=OutputPort(phantom, 1), CameraModel=model, PixelNoise=noise)
            algorithm = camera.GetClientSideObject()
            markers_in = camera.Markers.GetClientSideObject().GetOutputDataObject(0)
            seconds, sources, held, chosen = 0.0, [], [], {}
            for x in trials:
                pts = markers_in.GetPoints()
                for i, (u, v) in enumerate(x):
                    pts.SetPoint(i, u, v, 0.0)
                pts.Modified()
                markers_in.Modified()
                t, _ = best_of(lambda: (algorithm.Modified(), algorithm.Update()), 1)
                seconds += t
                table = algorithm.GetOutputDataObject(0)
                s = np.array([table.GetColumnByName("SourcePosition").GetComponent(0, c) for c in range(3)])
                found = np.array([table.GetColumnByName("ProjectionMatrix").GetComponent(0, c) for c in range(12)]).reshape(3, 4)
                h = np.c_[held_out, np.ones(len(held_out))] @ found.T
                held.append(np.mean(np.sum((h[:, :2] / h[:, 2:] - project(held_out)) ** 2, axis=1)))
                sources.append(np.sum((s - source) ** 2))
                name = table.GetColumnByName("CameraModel").GetValue(0)
                chosen[name] = chosen.get(name, 0) + 1
            rows.append(("AngioFusion " + model, count, noise, 1e3 * seconds / len(trials), np.sqrt(np.mean(sources)),
                         np.sqrt(np.mean(held)), ", ".join("%s %d" % kv for kv in sorted(chosen.items())) if model == "Automatic" else ""))
            Delete(camera)
        if opencv_ok:
            with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
                json.dump({"K": K.tolist(), "size": [512, 512], "source": source.tolist(),
                           "held_out": held_out.tolist(), "held_out_pixels": project(held_out).tolist(),
                           "trials": [{"frame": markers.tolist(), "pixels": x.tolist()} for x in trials]}, f)
            out = subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(os.path.abspath(__file__)), "Support", "opencv_camera.py"),
                                  f.name], capture_output=True, text=True)
            os.unlink(f.name)
            if out.returncode == 0:
                for model, r in json.loads(out.stdout).items():
                    rows.append(("OpenCV " + ("solvePnP" if model == "Known Intrinsics" else "calibrateCamera (pinhole)"),
                                 count, noise, r["ms"], r["source_rms_mm"], r["held_out_rms_px"], ""))
            else:
                print("OpenCV failed:", out.stderr[-300:])

print("Angiogram Camera, phantom PA_Left geometry (SID 1000 mm, 512 x 512, 0.4 mm pixels), %d trials each" % args.trials)
if not opencv_ok:
    print("(OpenCV rows missing: install python3-opencv)")
print("%-42s %7s %8s %9s %12s %14s  %s" % ("method", "markers", "noise px", "ms/camera", "source mm", "held-out px", "models chosen"))
for r in rows:
    print("%-42s %7d %8.1f %9.3f %12.3f %14.3f  %s" % r)


# Model choice on randomised scenes: held-out error of Automatic, Pinhole and Projective.
def random_scene(rng, aspect):
    count = int(rng.integers(8, 31))
    noise = rng.uniform(0.1, 1.0)
    distance = rng.uniform(450, 600) if rng.random() < 0.5 else rng.uniform(900, 1400)
    sid = distance + rng.uniform(250, 400)
    separation = rng.uniform(15, 30) if rng.random() < 0.25 else rng.uniform(160, 260)
    markers = np.c_[rng.uniform(-60, 60, (count, 2)), np.where(np.arange(count) % 2, 0.5, -0.5) * separation]
    R = rotation(rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-180, 180))
    f = sid / rng.uniform(0.2, 0.4)
    K = np.array([[f, 0, 511.5 + rng.uniform(-40, 40)], [0, aspect * f, 511.5 + rng.uniform(-40, 40)], [0, 0, 1]])
    source = R.T @ np.array([0.0, 0.0, -distance])
    P = K @ np.c_[R, -R @ source]
    h = np.c_[markers, np.ones(count)] @ P.T
    pixels = h[:, :2] / h[:, 2:] + rng.normal(0, noise, (count, 2))
    inside = rng.uniform(-1, 1, (600, 3))
    held = (inside[np.sum(inside ** 2, axis=1) <= 1][:200]) * np.array([75.0, 95.0, 85.0])
    return markers, pixels, P, held, noise


def held_error(P_true, P_found, held):
    a = np.c_[held, np.ones(len(held))] @ P_true.T
    b = np.c_[held, np.ones(len(held))] @ P_found.T
    return np.sqrt(np.mean(np.sum((a[:, :2] / a[:, 2:] - b[:, :2] / b[:, 2:]) ** 2, axis=1)))


models = ("Automatic", "Pinhole", "Projective")
print()
print("Model choice on %d randomised C-arm scenes each (8-30 markers, 0.1-1 px noise, narrow and wide"
      " cones, a quarter nearly flat; noise given in half): mean held-out error / the true model's" % args.scenes)
print("%-28s %10s %10s %11s %9s  %s" % ("detector", "Automatic", "Pinhole", "Projective", "ms/scene", "Automatic chose"))
rng = np.random.default_rng(11)
for label, aspect, truth in (("square pixels", 1.0, "Pinhole"), ("pixels 4% taller", 1.04, "Projective")):
    sums = {m: 0.0 for m in models}
    chosen, seconds = {}, 0.0
    for i in range(args.scenes):
        markers, pixels, P_true, held, noise = random_scene(rng, aspect)
        labels = ["M%02d" % k for k in range(len(markers))]
        frame_in, pixels_in = point_set(markers, labels), point_set(np.c_[pixels, np.zeros(len(pixels))], labels)
        for m in models:
            camera = AngiogramCamera(Input=frame_in, Markers=pixels_in, CameraModel=m, ImageSize=[1024, 1024],
                                     PixelNoise=noise if i % 2 else 0.0)
            algorithm = camera.GetClientSideObject()
            t, _ = best_of(lambda: (algorithm.Modified(), algorithm.Update()), 1)
            seconds += t
            table = algorithm.GetOutputDataObject(0)
            found = np.array([table.GetColumnByName("ProjectionMatrix").GetComponent(0, c) for c in range(12)]).reshape(3, 4)
            sums[m] += held_error(P_true, found, held)
            if m == "Automatic":
                name = table.GetColumnByName("CameraModel").GetValue(0)
                chosen[name] = chosen.get(name, 0) + 1
            Delete(camera)
        Delete(frame_in)
        Delete(pixels_in)
    print("%-28s %10.3f %10.3f %11.3f %9.2f  %s" % (label, sums["Automatic"] / sums[truth], sums["Pinhole"] / sums[truth],
                                                  sums["Projective"] / sums[truth], 1e3 * seconds / args.scenes,
                                                  ", ".join("%s %d" % kv for kv in sorted(chosen.items()))))
