"""Speed and accuracy of the Stereotactic Phantom for several settings (pvpython).

    pvpython Testing/Benchmarks/phantom_benchmark.py --plugin build/lib/.../AngioFusion.so

Angiograms: time for the four 512 x 512 views and, per DetectorSubsamples, the worst pellet
centroid error against P X and the mean pixel-area integration error against 8 x 8 rays per pixel.
Volume: time for the 256 x 256 x 64 CT and, per PartialVolumeSamples, the mean and worst voxel
error (HU) against 8 x 8 samples per pixel axis. ParaView has no analytic projector or voxeliser to
compare with; the ratio column compares each setting with the default one, and the last table sets
the phantom beside ParaView's own volume rendering of the same volume (the CPU ray caster at
512 x 512), the step every later benchmark will be measured against.
"""
import math
import os
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from af_measure import benchmark_parser, parse_and_load_plugin  # noqa: E402
from af_measure import best_of, pellet_centroid_errors, pellets_from_truth

from paraview import servermanager
from paraview.simple import *


def rerun(phantom):
    """Re-execute the source: a new seed changes nothing while the noise is off."""
    phantom.Seed = phantom.Seed + 1
    phantom.UpdatePipeline()


def array(data, name):
    return vtk_to_numpy(data.GetPointData().GetArray(name)).astype(np.float64)


def main():
    parser = benchmark_parser("also time ParaView's ray caster (needs a display)", plugin_required=True)
    parser.add_argument("--repeats", type=int, default=2)
    args = parse_and_load_plugin(parser, globals())
    print("threads: %d (%s backend)" % (vtkSMPTools.GetEstimatedNumberOfThreads(), vtkSMPTools.GetBackend()))

    # Angiograms.
    tiny = dict(SliceDimensions=[16, 16], NumberOfSlices=2)
    phantom = StereotacticPhantom(DetectorSubsamples=8, **tiny)
    phantom.UpdatePipeline()
    reference = [array(servermanager.Fetch(phantom, idx=p), "Unsubtracted") for p in range(1, 5)]
    truth = servermanager.Fetch(phantom, idx=5)
    pellets = pellets_from_truth(truth)
    print("\nAngiograms, four 512 x 512 views")
    print("%-20s %10s %8s %22s %22s" % ("DetectorSubsamples", "time (s)", "ratio", "worst centroid (px)", "mean |error| vs 8x8"))
    rows = []
    for n in (1, 2, 3, 4):
        phantom.DetectorSubsamples = n
        seconds, _ = best_of(lambda: rerun(phantom), args.repeats)
        images = [servermanager.Fetch(phantom, idx=p) for p in range(1, 5)]
        worst = max(max(pellet_centroid_errors(im, pellets).values()) for im in images)
        error = np.mean([np.abs(array(im, "Unsubtracted") - ref).mean() for im, ref in zip(images, reference)])
        rows.append((n, seconds, worst, error))
    default = [r for r in rows if r[0] == 3][0][1]
    for n, seconds, worst, error in rows:
        print("%-20d %10.3f %8.2f %22.4f %22.2e" % (n, seconds, seconds / default, worst, error))
    Delete(phantom)

    # Volume.
    phantom = StereotacticPhantom(GenerateAngiograms=0, PartialVolumeSamples=8)
    phantom.UpdatePipeline()
    reference = array(servermanager.Fetch(phantom, idx=0), "Intensity")
    print("\nVolume, 256 x 256 x 64 CT")
    print("%-22s %10s %8s %18s %18s" % ("PartialVolumeSamples", "time (s)", "ratio", "mean |error| HU", "worst |error| HU"))
    rows = []
    for s in (1, 2, 3, 4):
        phantom.PartialVolumeSamples = s
        seconds, _ = best_of(lambda: rerun(phantom), args.repeats)
        values = array(servermanager.Fetch(phantom, idx=0), "Intensity")
        rows.append((s, seconds, np.abs(values - reference).mean(), np.abs(values - reference).max()))
    default = [r for r in rows if r[0] == 2][0][1]
    for s, seconds, mean, worst in rows:
        print("%-22d %10.3f %8.2f %18.2f %18.1f" % (s, seconds, seconds / default, mean, worst))

    # Thread scaling of the default phantom.
    print("\nDefault phantom (volume and angiograms) by thread count")
    print("%-10s %10s %10s" % ("threads", "time (s)", "speed-up"))
    phantom.GenerateAngiograms = 1
    phantom.PartialVolumeSamples = 2
    single = None
    for threads in (1, vtkSMPTools.GetEstimatedNumberOfThreads()):
        vtkSMPTools.Initialize(threads)
        seconds, _ = best_of(lambda: rerun(phantom), args.repeats)
        single = single or seconds
        print("%-10d %10.3f %10.2f" % (threads, seconds, single / seconds))
    vtkSMPTools.Initialize(0)

    if args.render:
        # ParaView's own CPU ray caster on the same volume, for the later rendering benchmarks.
        phantom.GenerateAngiograms = 0
        phantom.UpdatePipeline()
        view = CreateRenderView()
        view.ViewSize = [512, 512]
        view.OrientationAxesVisibility = 0
        display = Show(OutputPort(phantom, 0), view)
        display.SetRepresentationType("Volume")
        display.VolumeRenderingMode = "Ray Cast Only"
        ColorBy(display, ("POINTS", "Intensity"))
        GetOpacityTransferFunction("Intensity").Points = [-1000, 0, 0.5, 0, 200, 0.05, 0.5, 0, 2200, 0.8, 0.5, 0]
        view.CameraPosition = [0, -900, 0]
        view.CameraFocalPoint = [0, 0, 0]
        view.CameraViewUp = [0, 0, 1]
        Render(view)
        print("\nParaView volume rendering of the same CT, 512 x 512")
        print("%-28s %14s" % ("mode", "ms / frame"))
        for shade in (0, 1):
            display.Shade = shade
            Render(view)
            frames = 10
            start = time.perf_counter()
            for k in range(frames):
                view.CameraPosition = [900 * math.sin(0.05 * k), -900 * math.cos(0.05 * k), 0]
                Render(view)
            print("%-28s %14.0f" % ("Ray Cast Only, %s" % ("shaded" if shade else "unshaded"),
                                    1000 * (time.perf_counter() - start) / frames))
        Delete(view)
    Delete(phantom)


if __name__ == "__main__":
    main()
