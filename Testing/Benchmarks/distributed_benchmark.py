"""AngioFusion on 1 and 2 MPI ranks of pvbatch (this machine's cores, unbound), same run: the "Over
Composite" representation of the real head CT in a 512 x 512 render view,
Isotropic Resample and Gantry Tilt Correction of it (each rank its piece), Colour Opacity and
Shaded (camera changes and a transfer-function change, each rank marching a depth segment of every
ray, and the first rank's share of the samples), beside ParaView's "Volume" / "Ray Cast Only"; and
the fixed-camera
path (Perspective Pyramid + Over Projection on the phantom: a new view and a re-render after an
opacity edit). Prints each time on 1 and 2 ranks and the largest pixel difference between the
two runs' images.

Run: pvpython Testing/Benchmarks/distributed_benchmark.py   (or ./run bench)
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from af_measure import benchmark_parser  # noqa: E402

parser = benchmark_parser("(accepted for ./run bench; this benchmark always renders)")
parser.add_argument("--worker", help="internal: run the measured pipeline here and write its results to this folder")
parser.add_argument("--views", type=int, default=4)
parser.add_argument("--threads", type=int, default=0,
                    help="threads per rank (VTK_SMP_MAX_THREADS); 0: VTK's default, every core")
args = parser.parse_args()
SIZE = 512


def worker(out):
    """The measured pipeline, in pvbatch (on every rank; this script runs on the first)."""
    from paraview.simple import (LoadPlugin, CreateRenderView, Show, Hide, Render, ColorBy, SaveScreenshot,
                                 GetColorTransferFunction, GetOpacityTransferFunction, OutputPort)
    import paraview.simple
    from af_measure import head_ct
    LoadPlugin(args.plugin, remote=False, ns=globals())
    results = {}

    # The fixed-camera path: a new view (another camera) and a re-render (an opacity edit).
    phantom = StereotacticPhantom(Modality="CT")
    localized = FrameLocalization(Input=OutputPort(phantom, 0))
    pyramid = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1))
    projection = OverProjection(Input=pyramid)
    projection.UpdatePipeline()
    start = time.time()
    pyramid.Camera = OutputPort(phantom, 3)
    projection.UpdatePipeline()
    results["fixed: new view"] = time.time() - start
    start = time.time()
    projection.ScalarOpacityUnitDistance = 2.0
    projection.UpdatePipeline()
    results["fixed: re-render"] = time.time() - start

    # The representation in a render view, beside ParaView's own.
    paraview.simple._DisableFirstRenderCameraReset()
    # The head CT as a NIfTI file read by the Medical Volume Reader: a source that every rank has
    # (an in-memory producer exists on the first rank only).
    import nibabel
    hu, spacing = head_ct()
    centre = [(hu.shape[2 - a] - 1) * spacing[a] / 2.0 for a in range(3)]
    affine = np.diag([-spacing[0], -spacing[1], spacing[2], 1.0])  # LPS x, y are RAS -x, -y
    affine[:3, 3] = [centre[0], centre[1], -centre[2]]
    path = os.path.join(out, "head.nii")
    nibabel.save(nibabel.Nifti1Image(np.ascontiguousarray(hu.transpose(2, 1, 0)), affine), path)
    ct = MedicalVolumeReader(FileName=path)

    # The resamplers compute each rank's piece of a volume the reader splits between the ranks:
    # the head CT to 0.5 mm cubic voxels (cubic B-spline), and a 15-degree tilt corrected (its
    # minimum as the fill: every rank reads the whole volume).
    ct.UpdatePipeline()
    for label, stage in (("Isotropic Resample to 0.5 mm", lambda: IsotropicResample(Input=ct, VoxelSize=0.5)),
                         ("Gantry Tilt Correction, 15 degrees",
                          lambda: GantryTiltCorrection(Input=ct, UserTilt=1, TiltAngle=15.0))):
        filter = stage()
        start = time.time()
        filter.UpdatePipeline()
        results["%s: compute" % label] = time.time() - start
        paraview.simple.Delete(filter)
    view = CreateRenderView(ViewSize=[SIZE, SIZE], OrientationAxesVisibility=0)
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    lut = GetColorTransferFunction("Intensity")
    lut.ApplyPreset("Black-Body Radiation", True)
    lut.RescaleTransferFunction(-1000.0, 2000.0)
    opacity = GetOpacityTransferFunction("Intensity")
    opacity.Points = [-1000, 0, 0.5, 0, 300, 0.004, 0.5, 0, 1000, 0.05, 0.5, 0, 2000, 0.3, 0.5, 0]
    angles = np.linspace(0.0, 2.0 * np.pi, args.views, endpoint=False)
    for label, kind, mode in (("Over Composite", "Over Composite", "Colour Opacity"),
                              ("Over Composite Shaded", "Over Composite", "Shaded"),
                              ("Ray Cast Only", "Volume", None)):
        display = Show(ct, view)
        display.SetRepresentationType(kind)
        if kind == "Volume":
            display.VolumeRenderingMode = "Ray Cast Only"
        else:
            display.CompositeMode = mode
        ColorBy(display, ("POINTS", "Intensity"))
        display.LookupTable, display.ScalarOpacityFunction = lut, opacity
        times = []
        for i, a in enumerate(angles):
            view.CameraPosition = [700.0 * np.sin(a), -700.0 * np.cos(a), 0.0]
            view.CameraFocalPoint, view.CameraViewUp, view.CameraViewAngle = [0, 0, 0], [0, 0, 1], 30.0
            start = time.time()
            Render(view)
            times.append(time.time() - start)
            SaveScreenshot(os.path.join(out, "%s-%d.png" % (label.replace(" ", ""), i)), view, ImageResolution=[SIZE, SIZE])
        start = time.time()
        opacity.Points = [-1000, 0, 0.5, 0, 300, 0.005, 0.5, 0, 1000, 0.05, 0.5, 0, 2000, 0.3, 0.5, 0]
        Render(view)
        results["%s: transfer-function change" % label] = time.time() - start
        opacity.Points = [-1000, 0, 0.5, 0, 300, 0.004, 0.5, 0, 1000, 0.05, 0.5, 0, 2000, 0.3, 0.5, 0]
        results["%s: camera change (median)" % label] = float(np.median(times[1:] if len(times) > 1 else times))
        results["%s: first view" % label] = times[0]
        if kind == "Over Composite":
            # How the last view's march was shared: the first rank's share of the samples.
            display.UpdatePropertyInformation()
            total = display.GetPropertyValue("LastMarchSamples")
            local = display.GetPropertyValue("LastLocalMarchSamples")
            results["%s: first rank's share of the samples" % label] = local / total if total > 0 else 1.0
        Hide(ct, view)
    paraview.simple.Delete(view)  # a view alive at exit breaks the GLX teardown under Xvfb
    with open(os.path.join(out, "times.json"), "w") as f:
        json.dump(results, f)


def compare():
    """Both runs, their times side by side and their images' difference."""
    from PIL import Image

    environment = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    environment["OMPI_MCA_mpi_yield_when_idle"] = "1"
    if args.threads > 0:
        environment["VTK_SMP_MAX_THREADS"] = str(args.threads)
    runs = {}
    folder = tempfile.mkdtemp(prefix="af-distributed-")
    for ranks in (1, 2):
        out = os.path.join(folder, "ranks%d" % ranks)
        os.makedirs(out)
        command = ["mpiexec", "-n", str(ranks)] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
        # Unbound, so that one rank's threads may use every core as two ranks' do.
        command += ["--oversubscribe", "--bind-to", "none", "pvbatch", os.path.abspath(__file__), "--plugin", args.plugin, "--worker", out,
                    "--views", str(args.views)]
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=environment)
        if result.returncode != 0:
            sys.exit("pvbatch on %d rank(s) failed:\n%s" % (ranks, result.stdout[-3000:]))
        with open(os.path.join(out, "times.json")) as f:
            runs[ranks] = json.load(f)

    print("AngioFusion on 1 and 2 MPI ranks of pvbatch, %d cores, %s, head CT 256x256x108 in a %d x %d view, "
          "%d views" % (os.cpu_count(), "%d thread(s) a rank" % args.threads if args.threads else "threads on every core",
                        SIZE, SIZE, args.views))
    print("%-46s %12s %12s" % ("measurement", "1 rank", "2 ranks"))
    for key in runs[1]:
        if key.endswith("share of the samples"):
            print("%-46s %12.2f %12.2f" % (key, runs[1][key], runs[2][key]))
        else:
            print("%-46s %9.0f ms %9.0f ms" % (key, 1000 * runs[1][key], 1000 * runs[2][key]))
    for label in ("OverComposite", "OverCompositeShaded", "RayCastOnly"):
        worst = 0
        for i in range(args.views):
            x = np.asarray(Image.open(os.path.join(folder, "ranks1", "%s-%d.png" % (label, i))), dtype=np.int16)
            y = np.asarray(Image.open(os.path.join(folder, "ranks2", "%s-%d.png" % (label, i))), dtype=np.int16)
            worst = max(worst, int(np.abs(x - y).max()))
        print("%s: largest pixel difference between 1 and 2 ranks over the views: %d/255" % (label, worst))
    shutil.rmtree(folder, ignore_errors=True)


# pvbatch must leave through the end of the script (MPI_Finalize), never sys.exit.
if args.worker:
    worker(args.worker)
else:
    compare()
