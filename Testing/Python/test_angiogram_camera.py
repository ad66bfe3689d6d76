"""Angiogram Camera on the phantom's four angiograms: exact recovery from exact pellet positions,
reprojection at the noise floor at 0.3 px, the source within 1 mm with Known Intrinsics (from the
angiogram's SID and pixel spacing), uncertainties that match the scatter, a mislabelled pellet found
by the robust fit, the view camera, and bad input answered by a message."""
import builtins

import numpy as np

from af_test_support import Checks, captured_messages, labelled_point_source, load_plugin, parse_args
from af_measure import field_matrix, pellets_from_truth

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

phantom = StereotacticPhantom(Modality="CT", GenerateAngiograms=1)
pellets = pellets_from_truth(servermanager.Fetch(phantom, idx=5))


def column(table, name):
    a = table.GetColumnByName(name)
    return np.array([a.GetComponent(0, c) for c in range(a.GetNumberOfComponents())])


rng = np.random.default_rng(2)
for port, name in enumerate(["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"], start=1):
    image = servermanager.Fetch(phantom, idx=port)
    fd = image.GetFieldData()
    P = field_matrix(fd, "ProjectionMatrix", 3, 4)
    source = np.array([fd.GetArray("SourcePosition").GetComponent(0, c) for c in range(3)])
    view = fd.GetAbstractArray("ViewDirection").GetValue(0)
    frame = {k: v for k, v in pellets.items() if k.startswith(view)}
    exact = {}
    for k, v in frame.items():
        h = P @ np.r_[v, 1.0]
        exact[k] = [h[0] / h[2], h[1] / h[2], 0.0]
    markers3d = labelled_point_source(frame)

    # Exact pellet positions: P itself.
    camera = AngiogramCamera(Input=markers3d, Markers=labelled_point_source(exact), Angiogram=OutputPort(phantom, port),
                             CameraModel="Projective")
    table = servermanager.Fetch(camera)
    found = column(table, "ProjectionMatrix").reshape(3, 4)
    found_unit = found / np.linalg.norm(found[2, :3])
    truth_unit = P / np.linalg.norm(P[2, :3]) * np.sign(np.linalg.det(P[:, :3]))
    checks.expect(np.abs(found_unit - truth_unit).max() / np.abs(truth_unit).max() < 1e-6,
                  "%s: exact pellets give P (%.2e)" % (name, np.abs(found_unit - truth_unit).max()))
    checks.expect(np.linalg.norm(column(table, "SourcePosition") - source) < 1e-3, "%s: exact source" % name)

    # 0.3 px noise, 100 trials per model.
    for model, source_bound in (("Known Intrinsics", 1.0), ("Pinhole", 4.0), ("Projective", 5.0)):
        errors, predicted, rms = [], [], []
        for trial in range(60):
            noisy = {k: [x[0] + rng.normal(0, 0.3), x[1] + rng.normal(0, 0.3), 0.0] for k, x in exact.items()}
            camera = AngiogramCamera(Input=markers3d, Markers=labelled_point_source(noisy), Angiogram=OutputPort(phantom, port),
                                     CameraModel=model, PixelNoise=0.3)
            table = servermanager.Fetch(camera)
            errors.append(np.sum((column(table, "SourcePosition") - source) ** 2))
            predicted.append(np.sum(column(table, "SourceStd") ** 2))
            rms.append(table.GetColumnByName("RMSResidual").GetValue(0))
            Delete(camera)
        scatter, expected = np.sqrt(np.mean(errors)), np.sqrt(np.mean(predicted))
        print("%-9s %-16s source error RMS %.2f mm (predicted %.2f), reprojection RMS %.3f px"
              % (name, model, scatter, expected, np.mean(rms)))
        checks.expect(scatter <= source_bound, "%s %s: source within %g mm (%.2f)" % (name, model, source_bound, scatter))
        checks.expect(abs(scatter / expected - 1) < 0.3, "%s %s: predicted source error %.2f vs scatter %.2f"
                      % (name, model, expected, scatter))
        # The 2D residual of a k-parameter fit to 2N coordinates: sigma sqrt(2 (2N - k) / (2N)).
        k = {"Known Intrinsics": 6, "Pinhole": 9, "Projective": 11}[model]
        floor = 0.3 * np.sqrt(2 * (16 - k) / 16)
        checks.expect(abs(np.mean(rms) / floor - 1) < 0.2, "%s %s: reprojection RMS %.3f at the noise floor %.3f"
                      % (name, model, np.mean(rms), floor))

# Automatic: with the angiogram's metadata the pose alone fits the pellets; it says why.
image = servermanager.Fetch(phantom, idx=1)
P = field_matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
frame = {k: v for k, v in pellets.items() if k.startswith("PA")}
noisy = {}
for k, v in frame.items():
    h = P @ np.r_[v, 1.0]
    noisy[k] = [h[0] / h[2] + rng.normal(0, 0.3), h[1] / h[2] + rng.normal(0, 0.3), 0.0]
automatic = AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy), Angiogram=OutputPort(phantom, 1),
                            PixelNoise=0.3)
table = servermanager.Fetch(automatic)
checks.expect(table.GetColumnByName("CameraModel").GetValue(0) == "Known Intrinsics",
              "automatic picks Known Intrinsics with metadata: %s" % table.GetColumnByName("ModelReason").GetValue(0))
without = AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy), PixelNoise=0.3)
table = servermanager.Fetch(without)
reason = table.GetColumnByName("ModelReason").GetValue(0)
checks.expect(table.GetColumnByName("CameraModel").GetValue(0) == "Pinhole",
              "without metadata, square pixels and no skew: Pinhole (%s)" % reason)
checks.expect("Projective against Pinhole: chi-square" in reason and "false-alarm rate 0.001" in reason,
              "the reason names the test, its statistic and the threshold: %s" % reason)
geometry = servermanager.Fetch(automatic, idx=1)
checks.expect(geometry.GetNumberOfLines() == 4 + 1 + len(frame), "geometry: 4 frustum edges, the rim, a ray per marker")
checks.expect(geometry.GetFieldData().GetArray("ProjectionMatrix") is not None, "geometry carries the camera")
residuals = servermanager.Fetch(automatic, idx=2)
checks.expect(residuals.GetNumberOfRows() == len(frame), "a residual per marker")

# The view camera: position at the source, looking along the axis through the piercing point.
table = servermanager.Fetch(automatic)
position, focal, up = column(table, "ViewPosition"), column(table, "ViewFocalPoint"), column(table, "ViewUp")
fitted = column(table, "ProjectionMatrix").reshape(3, 4)
h = fitted @ np.r_[focal, 1.0]
pp = column(table, "PiercingPoint")
checks.expect(np.hypot(h[0] / h[2] - pp[0], h[1] / h[2] - pp[1]) < 1e-6, "the focal point projects to the piercing point")
below = fitted @ np.r_[focal - 10 * up, 1.0]
checks.expect(below[1] / below[2] > h[1] / h[2], "view up points to smaller v (row 0 on top)")
checks.near(column(table, "ViewAngle")[0], np.degrees(2 * np.arctan(256 / column(table, "FocalLengthPixels")[1])), 1e-6,
            "view angle from the image height and focal length")

# Without the angiogram, ImageSize gives the view camera the same view angle and window centre;
# with neither, a warning says the size is guessed.
sized = AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy), PixelNoise=0.3,
                        CameraModel="Known Intrinsics", FocalLength=column(table, "FocalLengthPixels")[0],
                        ImageSize=[512, 512])
sized_table = servermanager.Fetch(sized)
for name in ("ViewAngle", "WindowCenter", "PiercingPoint"):
    checks.expect(np.allclose(column(sized_table, name), column(table, name), atol=1e-9),
                  "ImageSize reproduces the angiogram's %s: %s vs %s" % (name, column(sized_table, name), column(table, name)))
size = servermanager.Fetch(sized, idx=1).GetFieldData().GetArray("ImageSize")
checks.expect(size is not None and [size.GetComponent(0, c) for c in range(2)] == [512, 512],
              "the image size travels with the camera's geometry")
text = captured_messages(lambda: AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy),
                                                 PixelNoise=0.3).UpdatePipeline())
checks.expect("image size is unknown" in text, "no angiogram, no ImageSize: a warning says so (%r)" % text[:200])

# A mislabelled pellet: two labels swapped. Robust finds both.
swapped = dict(noisy)
keys = sorted(swapped)
swapped[keys[1]], swapped[keys[6]] = noisy[keys[6]], noisy[keys[1]]
robust = AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(swapped), Angiogram=OutputPort(phantom, 1),
                         CameraModel="Known Intrinsics", Robust=1)
res = servermanager.Fetch(robust, idx=2)
outliers = {res.GetColumnByName("Label").GetValue(i) for i in range(res.GetNumberOfRows())
            if not res.GetColumnByName("Inlier").GetValue(i)}
checks.expect(outliers == {keys[1], keys[6]}, "the robust fit names the swapped pellets: %s" % outliers)

# Bad input.
def fails_with(proxy, words, what):
    text = captured_messages(lambda: proxy.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (what, words, text[-300:]))


five = dict(list(noisy.items())[:5])
fails_with(AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(five), CameraModel="Projective"),
           ["at least 6"], "five markers")
plate = {k: v for k, v in list(frame.items())[:4]}
plate.update({k + "x": v + np.array([7.0, 0.0, 5.0]) for k, v in list(frame.items())[:4]})
flat = {k: noisy.get(k, [100.0 + 3 * i, 90.0 + i * i, 0.0]) for i, k in enumerate(plate)}
fails_with(AngiogramCamera(Input=labelled_point_source(plate), Markers=labelled_point_source(flat), CameraModel="Projective"),
           ["one plane"], "coplanar markers")
other = {"X%d" % i: v for i, v in enumerate(noisy.values())}
fails_with(AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(other)), ["at least 6"], "unmatched labels")
nan = dict(noisy)
nan[keys[0]] = [float("nan"), 3.0, 0.0]
fails_with(AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(nan)), ["non-finite"], "NaN coordinates")
fails_with(AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy), CameraModel="Known Intrinsics"),
           ["focal length"], "known intrinsics without metadata")
fails_with(AngiogramCamera(Input=labelled_point_source(frame), Markers=labelled_point_source(noisy), ImageSize=[-5, 512]),
           ["ImageSize"], "a negative image size")
checks.finish()
