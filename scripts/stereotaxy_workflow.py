"""The common stereotaxy workflow in one call: a CT (or MR) and its angiograms to renderings in each
angiogram's perspective, overlaid on it.

    CT -> Gantry Tilt Correction -> Frame Localization (frame mm)
    each angiogram -> Angiogram Fiducial Detection -> Angiogram Camera (its 3x4 projection)
    CT in frame mm + camera -> Perspective Pyramid -> Over Projection -> Angiogram Fusion
    and, in an Angiogram View per angiogram, the angiogram with its pyramid as "Over Composite"

As a module (pvpython or the GUI's Python shell, the plugin loaded):

    import sys; sys.path.insert(0, "scripts")
    from stereotaxy_workflow import stereotaxy_workflow
    steps = stereotaxy_workflow(ct, [left, right])   # any sources or output ports
    steps["fusion"].UpdatePipeline()

From the command line, on the built-in phantom (a 10-degree gantry tilt, the PA stereo pair):

    scripts/with-xvfb pvpython scripts/stereotaxy_workflow.py --plugin build/lib/paraview-5.11/plugins/AngioFusion/AngioFusion.so --output out/workflow

or with your own files: --ct a_file_of_the_series.dcm --angiogram left.dcm --angiogram right.dcm.
"""
import argparse
import os


def _simple():
    from paraview import simple
    if not hasattr(simple, "GantryTiltCorrection"):
        simple._add_functions(vars(simple))  # the plugin was loaded into another namespace
    return simple


def stereotaxy_workflow(ct, angiograms, frame_model="AngioFusionPhantom", modality="CT", colours=None,
                        opacity=None, slice_spacing=2.0, mode="Colour Opacity", unit_distance=1.0, show=True,
                        view_size=(512, 512)):
    """Build the pipeline; returns a dict of its proxies by step: "tilt", "frame", and per angiogram
    (lists, in the order given) "pellets", "camera", "pyramid", "rendering", plus "fusion" (side by
    side for a stereo pair) and, with `show`, "views" (an Angiogram View per angiogram showing it
    with its pyramid as Over Composite). colours, opacity: ParaView transfer functions (by default
    the CT's, from the colour map editor of the array "Intensity"); unit_distance: their opacity's
    unit distance in mm, for the renderings and the views alike, so that both show one image."""
    simple = _simple()
    angiograms = list(angiograms)
    if not 1 <= len(angiograms) <= 2:
        raise ValueError("give one angiogram, or the two of a stereo pair")
    if colours is None:
        colours = simple.GetColorTransferFunction("Intensity")
    if opacity is None:
        opacity = simple.GetOpacityTransferFunction("Intensity")
    steps = {"tilt": simple.GantryTiltCorrection(Input=ct)}
    steps["frame"] = simple.FrameLocalization(Input=steps["tilt"], FrameModel=frame_model, Modality=modality)
    for name in ("pellets", "camera", "pyramid", "rendering"):
        steps[name] = []
    for angiogram in angiograms:
        pellets = simple.AngiogramFiducialDetection(Input=angiogram, FrameModel=frame_model)
        camera = simple.AngiogramCamera(Input=simple.OutputPort(pellets, 2), Markers=simple.OutputPort(pellets, 1),
                                        Angiogram=angiogram)
        pyramid = simple.PerspectivePyramid(Input=steps["frame"], Camera=camera, SliceSpacing=slice_spacing)
        rendering = simple.OverProjection(Input=pyramid, Mode=mode, ColorTransferFunction=colours,
                                          OpacityTransferFunction=opacity, ScalarOpacityUnitDistance=unit_distance)
        for name, proxy in zip(("pellets", "camera", "pyramid", "rendering"), (pellets, camera, pyramid, rendering)):
            steps[name].append(proxy)
    steps["fusion"] = simple.AngiogramFusion(Input=angiograms, Rendering=steps["rendering"],
                                             StereoMode="Side By Side" if len(angiograms) == 2 else "None")
    if show:
        steps["views"] = []
        for angiogram, pyramid in zip(angiograms, steps["pyramid"]):
            view = simple.CreateView("AngiogramView")
            simple.AssignViewToLayout(view)  # the GUI draws only views in a layout
            view.ViewSize = list(view_size)
            image = simple.Show(angiogram, view)
            image.SetRepresentationType("Slice")
            composite = simple.Show(pyramid, view)
            composite.SetRepresentationType("Over Composite")
            simple.ColorBy(composite, ("POINTS", "Intensity"))
            composite.LookupTable, composite.ScalarOpacityFunction = colours, opacity
            composite.CompositeMode = mode
            composite.ScalarOpacityUnitDistance = unit_distance
            simple.ResetCamera(view)
            steps["views"].append(view)
    return steps


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plugin", required=True, help="path of AngioFusion.so")
    parser.add_argument("--ct", help="a CT file (any file of a DICOM series, or NIfTI); default: the phantom's")
    parser.add_argument("--angiogram", action="append", help="an angiogram (give two for a stereo pair)")
    parser.add_argument("--output", default="out/workflow", help="folder for the fused image and the views")
    args = parser.parse_args()
    from paraview import simple
    simple.LoadPlugin(args.plugin, remote=False, ns=globals())
    simple = _simple()
    if args.ct:
        ct = simple.MedicalVolumeReader(FileName=args.ct)
        angiograms = [simple.AngiogramReader(FileName=path) for path in args.angiogram or []]
    else:
        phantom = simple.StereotacticPhantom(Modality="CT", GantryTilt=10.0, NumberOfSlices=40, SliceSpacing=3.0,
                                             SliceThickness=3.0)
        ct, angiograms = simple.OutputPort(phantom, 0), [simple.OutputPort(phantom, 1), simple.OutputPort(phantom, 2)]
    colours = simple.GetColorTransferFunction("Intensity")
    colours.ApplyPreset("Black-Body Radiation", True)
    colours.RescaleTransferFunction(-200.0, 2000.0)
    opacity = simple.GetOpacityTransferFunction("Intensity")
    opacity.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.004, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
    steps = stereotaxy_workflow(ct, angiograms, colours=colours, opacity=opacity)
    os.makedirs(args.output, exist_ok=True)
    simple.SaveData(os.path.join(args.output, "fused.png"), proxy=steps["fusion"])
    for number, view in enumerate(steps["views"]):
        simple.SaveScreenshot(os.path.join(args.output, "view_%d.png" % number), view)
    for camera in steps["camera"]:
        camera.UpdatePropertyInformation()
        print(camera.GetPropertyValue("CameraInfo").splitlines()[0])
    print("written to", args.output)


if __name__ == "__main__":
    main()
