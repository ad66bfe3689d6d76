"""AngioFusion demo (pvbatch, under Xvfb): build the stereotactic phantom, render it, write the
simulated angiograms, localise the frame, recover the angiograms' cameras, render the CT in their
geometry (the thesis's figures) and fuse it with the angiograms in stereo; then the same renderings
of the real head CT. Reports what was made, how long it took and how well it overlays.

    scripts/with-xvfb pvbatch scripts/demo.py --plugin build/lib/.../AngioFusion.so --output out/demo
"""
import argparse
import json
import os
import platform
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_measure import (camera_table, centred_head_ct_image, field_matrix, image_array, image_geometry,
                        pellet_centroid_errors, pellets_from_truth, pose_error, source_of, write_png)

from paraview import servermanager
from paraview.simple import *

VIEWS = ["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"]


def render_volume(source, path, size):
    view = CreateRenderView()
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    display = Show(OutputPort(source, 0), view)
    display.SetRepresentationType("Volume")
    ColorBy(display, ("POINTS", "Intensity"))
    lut = GetColorTransferFunction("Intensity")
    lut.RGBPoints = [-1000, 0, 0, 0, 0, 0.85, 0.55, 0.45, 300, 1.0, 0.3, 0.25, 1000, 1, 0.95, 0.85,
                     2200, 1, 1, 1]
    pwf = GetOpacityTransferFunction("Intensity")
    pwf.Points = [-1000, 0, 0.5, 0, -300, 0, 0.5, 0, 100, 0.02, 0.5, 0, 250, 0.6, 0.5, 0,
                  700, 0.05, 0.5, 0, 1200, 0.5, 0.5, 0, 2200, 0.9, 0.5, 0]
    # An oblique view from the front, the patient's left, and above.
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = [420.0, -700.0, 260.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 24.0
    start = time.perf_counter()
    Render(view)
    first = time.perf_counter() - start
    start = time.perf_counter()
    frames = 5
    for _ in range(frames):
        view.CameraPosition = view.CameraPosition  # a re-render of the same frame
        Render(view)
    per_frame = (time.perf_counter() - start) / frames
    SaveScreenshot(path, view, ImageResolution=size)
    Delete(view)
    return first, per_frame


def tilt_correction_demo(output, report):
    """A CT of the phantom with a 20 degree gantry tilt, corrected and resampled to 1 mm voxels;
    writes the mid-sagittal plane as stored (sheared) beside the corrected one."""
    tilted = StereotacticPhantom(GantryTilt=20.0, GenerateAngiograms=0, NumberOfSlices=60)
    corrected = GantryTiltCorrection(Input=OutputPort(tilted, 0), OutputExtent="Pad To Data")
    cubic = IsotropicResample(Input=corrected, VoxelSize=1.0)
    timings = {}
    for name, proxy in (("phantom", tilted), ("tilt_correction", corrected), ("isotropic_resample", cubic)):
        start = time.perf_counter()
        proxy.UpdatePipeline()
        timings[name + "_seconds"] = round(time.perf_counter() - start, 3)
    before = servermanager.Fetch(tilted, idx=0)
    after = servermanager.Fetch(corrected)
    resampled = servermanager.Fetch(cubic)

    def sagittal(image):
        w, h, s = image.GetDimensions()
        v = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(s, h, w)[:, :, w // 2]
        return np.clip((v + 200.0) / 1400.0 * 255.0, 0, 255).astype(np.uint8)[::-1]  # superior up

    a, b = sagittal(before), sagittal(after)
    rows = max(a.shape[0], b.shape[0])
    pad = lambda x: np.vstack([x, np.zeros((rows - x.shape[0], x.shape[1]), np.uint8)])
    path = os.path.join(output, "tilt_correction_sagittal.png")
    # Slices are 2 mm apart: repeat rows so the picture has the volume's proportions.
    write_png(path, np.repeat(np.hstack([pad(a), np.zeros((rows, 8), np.uint8), pad(b)]), 2, axis=0))
    report["images"].append(os.path.basename(path))
    field = after.GetFieldData()
    return {
        "file": os.path.basename(path),
        "gantry_tilt_degrees": 20.0,
        "corrected_tilt_degrees": round(field.GetArray("CorrectedGantryTilt").GetValue(0), 6),
        "corrected_dimensions": after.GetDimensions(),
        "corrected_spacing_mm": after.GetSpacing(),
        "isotropic_dimensions": resampled.GetDimensions(),
        "isotropic_spacing_mm": resampled.GetSpacing(),
        **timings,
    }


def localization_demo(phantom, modality, output, report):
    """Frame Localization on the phantom: residual, frame error against the truth, and a slice with
    the rod sections it found marked (white: used, grey: rejected or unassigned)."""
    localization = FrameLocalization(Input=phantom)
    start = time.perf_counter()
    localization.UpdatePipeline()
    seconds = time.perf_counter() - start
    volume = servermanager.Fetch(phantom)
    sections = servermanager.Fetch(localization, idx=1)
    fd = sections.GetFieldData()
    found = field_matrix(fd, "FrameFromScanner", 4, 4)
    worst, angle = pose_error(found, field_matrix(volume.GetFieldData(), "FrameFromScanner", 4, 4))
    origin, scanner_from_index, dims = image_geometry(volume)
    k = dims[2] // 2
    values = vtk_to_numpy(volume.GetPointData().GetScalars()).reshape(dims[2], dims[1], dims[0])[k]
    lo, hi = np.percentile(values, [1, 99.5])
    pixels = np.clip(255.0 * (values - lo) / max(hi - lo, 1e-9), 0, 255).astype(np.uint8) // 2
    pd = sections.GetPointData()
    slice_of, used = vtk_to_numpy(pd.GetArray("Slice")), vtk_to_numpy(pd.GetArray("Used"))
    scanner = vtk_to_numpy(pd.GetArray("ScannerPosition"))
    index_from_scanner = np.linalg.inv(scanner_from_index)
    for p, s, u in zip(scanner, slice_of, used):
        if s != k:
            continue
        i, j, _ = np.rint(index_from_scanner @ (p - origin)).astype(int)
        for d in range(-4, 5):
            for y, x in ((j, i + d), (j + d, i)):
                if 0 <= y < dims[1] and 0 <= x < dims[0]:
                    pixels[y, x] = 255 if u else 160
    path = os.path.join(output, "frame_localization_%s.png" % modality.lower())
    write_png(path, np.repeat(np.repeat(pixels, 2, axis=0), 2, axis=1))
    report["images"].append(os.path.basename(path))
    entry = {"file": os.path.basename(path), "seconds": round(seconds, 3),
             "rms_residual_mm": round(fd.GetArray("RMSResidual").GetValue(0), 4),
             "sections_used": int(fd.GetArray("SectionsUsed").GetValue(0)),
             "slices_used": int(fd.GetArray("SlicesUsed").GetValue(0)),
             "outliers": int(fd.GetArray("Outliers").GetValue(0)),
             "frame_error_mm": round(worst, 4), "frame_error_degrees": round(angle, 5)}
    Delete(localization)
    return entry


def rgb_png(path, rgb, report):
    """Write a float RGB(A) image (rows = v, 0..1, premultiplied over black) as a PNG."""
    write_png(path, np.clip(np.rint(255.0 * rgb[..., :3]), 0, 255).astype(np.uint8))
    report["images"].append(os.path.basename(path))


def rendering_of(proxy, size=512):
    """The Over Projection's RGBA on the full size x size detector grid."""
    image = servermanager.Fetch(proxy)
    e = image.GetExtent()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("Rendering")).reshape(e[3] - e[2] + 1, e[1] - e[0] + 1, -1)
    full = np.zeros((size, size, rgba.shape[2]))
    full[e[2]:e[3] + 1, e[0]:e[1] + 1] = rgba
    return full


def timed(proxy):
    start = time.perf_counter()
    proxy.UpdatePipeline()
    return round(time.perf_counter() - start, 3)


def functions(name, lo, hi, points, preset="Black-Body Radiation"):
    colours = GetColorTransferFunction(name)
    colours.ApplyPreset(preset, True)
    colours.RescaleTransferFunction(lo, hi)
    opacity = GetOpacityTransferFunction(name)
    opacity.Points = points
    return colours, opacity


def angiogram_rendering_demo(output, report):
    """The thesis's figures (4.10-4.15) on the phantom through its recovered cameras and on the
    real head CT: heated-object and shaded renderings, vessels over a cortex matte, and the fused
    angiogram/rendering stereo pair, with the times and the overlay errors."""
    entry = {"views": {}}
    phantom = StereotacticPhantom(Modality="CT", AngiogramNoise=0.02)
    ct = FrameLocalization(Input=phantom)
    heated = functions("Intensity", -200.0, 1600.0, [-200.0, 0.0, 0.5, 0.0, 20.0, 0.0, 0.5, 0.0, 60.0, 0.004,
                                                     0.5, 0.0, 300.0, 0.01, 0.5, 0.0, 1600.0, 0.15, 0.5, 0.0])
    angiograms, renderings = [], []
    for port, name in ((1, "PA_Left"), (2, "PA_Right")):
        angiogram = OutputPort(phantom, port)
        pellets = AngiogramFiducialDetection(Input=angiogram)
        camera = AngiogramCamera(Input=OutputPort(pellets, 2), Markers=OutputPort(pellets, 1), Angiogram=angiogram)
        table = servermanager.Fetch(camera)
        P_hat = np.array([table.GetColumnByName("ProjectionMatrix").GetComponent(0, c) for c in range(12)]).reshape(3, 4)
        P_true = field_matrix(servermanager.Fetch(phantom, idx=port).GetFieldData(), "ProjectionMatrix", 3, 4)
        truth = servermanager.Fetch(phantom, idx=5)
        column = truth.GetColumnByName
        points = [np.array([column(c).GetValue(r) for c in ("FrameX", "FrameY", "FrameZ")])
                  for r in range(truth.GetNumberOfRows()) if column("Kind").GetValue(r) in ("Pellet", "VesselJoint")]
        project = lambda M, X: (lambda h: h[:2] / h[2])(M @ np.r_[X, 1.0])
        overlay = max(np.linalg.norm(project(P_hat, X) - project(P_true, X)) for X in points
                      if 0 <= project(P_true, X)[0] < 512 and 0 <= project(P_true, X)[1] < 512)
        pyramid = PerspectivePyramid(Input=ct, Camera=camera, SliceSpacing=1.0)
        warp = timed(pyramid)
        view = {"warp_seconds": warp, "max_overlay_error_px": round(float(overlay), 4),
                "pyramid_samples": pyramid.GetDataInformation().GetNumberOfPoints()}
        semi = OverProjection(Input=pyramid, Mode="Colour Opacity", ColorTransferFunction=heated[0],
                              OpacityTransferFunction=heated[1])
        view["heated_object_seconds"] = timed(semi)
        rgb_png(os.path.join(output, "rendering_heated_%s.png" % name), rendering_of(semi), report)
        # Opaque and shaded: the volume's own gradients, segments pre-integrated (an opacity per
        # 0.1 mm changes within one 1 mm slice).
        shaded = OverProjection(Input=pyramid, SourceVolume=ct, Mode="Shaded", ColorTransferFunction=heated[0],
                                OpacityTransferFunction=heated[1], ScalarOpacityUnitDistance=0.1,
                                Preintegrated=1)
        view["shaded_seconds"] = timed(shaded)
        rgb_png(os.path.join(output, "rendering_shaded_%s.png" % name), rendering_of(shaded), report)
        entry["views"][name] = view
        angiograms.append(angiogram)
        renderings.append(semi)
    # Vessels (260 HU) in white over the brain (35 HU) in the heated table, the scalp and skull cut
    # away by a feathered sphere matte inside the skull (thesis Fig. 4.13).
    brain = functions("Intensity", 0.0, 300.0, [0.0, 0.0, 0.5, 0.0, 25.0, 0.003, 0.5, 0.0, 45.0, 0.003, 0.5, 0.0,
                                                150.0, 0.2, 0.5, 0.0, 300.0, 1.0, 0.5, 0.0])
    brain[0].RGBPoints = [0.0, 0.0, 0.0, 0.0, 35.0, 0.8, 0.2, 0.0, 60.0, 1.0, 0.6, 0.0, 150.0, 1.0, 1.0, 1.0,
                          300.0, 1.0, 1.0, 1.0]
    cortex = OverProjection(Input=PerspectivePyramid(Input=ct, Camera=OutputPort(phantom, 1), SliceSpacing=1.0),
                            SourceVolume=ct, Mode="Shaded", ColorTransferFunction=brain[0], OpacityTransferFunction=brain[1],
                            Matte="In", MatteFeather=5.0)
    cortex.MatteShape = "Sphere"
    cortex.MatteShape.Center = [0.0, 0.0, 5.0]
    cortex.MatteShape.Radius = 60.0
    entry["vessels_over_cortex_seconds"] = timed(cortex)
    rgb_png(os.path.join(output, "rendering_vessels_over_cortex_PA_Left.png"), rendering_of(cortex), report)
    # The fused stereo pair: side by side for free viewing, the subtracted vessels in red over the
    # rendering; and red-cyan, the subtracted angiogram (vessels dark) blended with the rendering.
    for layout, file, fusion in (
        ("Side By Side", "fused_stereo_side_by_side.png", dict(FusionMode="Vessels In Colour")),
        ("Anaglyph", "fused_stereo_anaglyph.png",
         dict(FusionMode="Blend", AngiogramArray="Subtracted", InvertAngiogram=1, RenderingWeight=0.6))):
        fused = AngiogramFusion(Input=angiograms, Rendering=renderings, StereoMode=layout, **fusion)
        entry.setdefault("fusion_seconds", {})[layout] = timed(fused)
        image = servermanager.Fetch(fused)
        w, h, _ = image.GetDimensions()
        rgb_png(os.path.join(output, file), vtk_to_numpy(image.GetPointData().GetArray("Fused")).reshape(h, w, 3), report)

    # The real head CT (InVesalius Cranium) from a PA camera like the phantom's.
    image, _, _ = centred_head_ct_image(name="HU")
    head = source_of(image)
    K = np.array([[2500.0, 0, 255.5], [0, 2500.0, 255.5], [0, 0, 1]])
    R = np.array([[-1.0, 0, 0], [0, 0, -1.0], [0, -1.0, 0]])  # source posterior, rows head to feet
    P = K @ np.c_[R, -R @ np.array([0.0, 750.0, 0.0])]
    camera_source = source_of(camera_table(P))
    pyramid = PerspectivePyramid(Input=head, Camera=camera_source, SliceSpacing=1.0)
    entry["head_ct"] = {"warp_seconds": timed(pyramid)}
    head_heated = functions("HU", -200.0, 1600.0, [-1024.0, 0.0, 0.5, 0.0, -200.0, 0.0, 0.5, 0.0, 100.0, 0.004, 0.5,
                                                   0.0, 400.0, 0.02, 0.5, 0.0, 1600.0, 0.2, 0.5, 0.0])
    for mode, file, unit in (("Colour Opacity", "head_ct_heated.png", 1.0), ("Shaded", "head_ct_shaded.png", 0.1)):
        shaded = mode == "Shaded"
        r = OverProjection(Input=pyramid, Mode=mode, ColorTransferFunction=head_heated[0],
                           OpacityTransferFunction=head_heated[1], ScalarOpacityUnitDistance=unit,
                           SourceVolume=head if shaded else None, Preintegrated=int(shaded))
        entry["head_ct"][mode] = timed(r)
        rgb_png(os.path.join(output, file), rendering_of(r), report)
    return entry


def chart_png(path, port, x, series, title, report):
    """A table from one of a proxy's output ports as a line chart (ParaView's Line Chart View)."""
    view = CreateView("XYChartView")
    view.ViewSize = [640, 420]
    view.ChartTitle = title
    view.LeftAxisTitle = ""
    view.BottomAxisTitle = x
    display = Show(port, view)
    display.UseIndexForXAxis = 0
    display.XArrayName = x
    display.SeriesVisibility = series
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[640, 420])
    Delete(display)
    Delete(view)
    report["images"].append(os.path.basename(path))


def psf_demo(output, report):
    """The rendering's PSF and MTF at the thesis's scale (one voxel per pixel, 750 mm, the default
    antialiasing):
    the 2D PSF, its profiles and the MTF from the PSF and from random fields for the grid turned
    about all three axes (thesis Figs. 5.7-5.9), and the FWHM against a turn about v (Fig. 5.6)."""
    psf = RenderingPSF(Camera=None, Rotation=[20.0, 30.0, 40.0], SweepAxis="None")
    seconds = timed(psf)
    image = servermanager.Fetch(psf, idx=0)
    n = image.GetDimensions()[0]
    p = np.nan_to_num(vtk_to_numpy(image.GetPointData().GetArray("PSF")).reshape(n, n))
    grey = np.clip(p, 0.0, 1.0)
    rgb = np.stack([grey ** 0.5, grey, grey ** 2], axis=-1)  # a warm grey ramp
    big = np.kron(rgb, np.ones((8, 8, 1)))
    rgb_png(os.path.join(output, "psf_2d.png"), big, report)
    chart_png(os.path.join(output, "psf_profiles.png"), OutputPort(psf, 1), "Offset (px)",
              ["Horizontal (u)", "Vertical (v)"], "PSF profiles through the centre", report)
    chart_png(os.path.join(output, "psf_mtf.png"), OutputPort(psf, 3), "Frequency (cycles/px)",
              ["MTF u (PSF)", "MTF v (PSF)", "MTF u (fields)", "MTF v (fields)"], "MTF: from the PSF and from random fields",
              report)
    # Fig. 5.6: the grid along the axes, turned about v from 0 to 90 degrees.
    sweep = RenderingPSF(Camera=None, NumberOfVoxels=8, NumberOfFields=0, SweepAxis="v",
                         SweepVoxels=128)
    chart_png(os.path.join(output, "psf_fwhm_by_angle.png"), OutputPort(sweep, 4), "Angle (deg)",
              ["FWHM u (Gaussian)", "FWTM u (Gaussian)", "FWHM u (direct)"], "FWHM and FWTM against a turn about v",
              report)
    Delete(sweep)
    t = servermanager.Fetch(psf, idx=5)
    summary = {t.GetColumn(0).GetValue(i): [round(t.GetColumn(1).GetValue(i), 4), round(t.GetColumn(2).GetValue(i), 4)]
               for i in range(t.GetNumberOfRows())}
    Delete(psf)
    return {"seconds": seconds, "rotation_degrees": [20.0, 30.0, 40.0], "antialiasing": "Supersampled",
            "summary": summary}


def cine_demo(output, report):
    """A 12-frame orbit of the phantom CT round a target, the planned path and a cursor drawn in
    place (PNG frames and an Ogg Theora movie in cine/)."""
    from cine_loop import orbit_cine
    phantom = StereotacticPhantom(Modality="CT", GenerateAngiograms=0)
    ct = FrameLocalization(Input=phantom)
    colour, opacity = functions("Intensity", 0.0, 400.0, [-1000.0, 0.0, 0.5, 0.0, 150.0, 0.0, 0.5, 0.0, 230.0, 0.4, 0.5,
                                                         0.0, 300.0, 0.4, 0.5, 0.0, 380.0, 0.0, 0.5, 0.0, 1100.0, 0.0,
                                                         0.5, 0.0, 1200.0, 0.01, 0.5, 0.0, 3000.0, 0.01, 0.5, 0.0])
    result = orbit_cine(ct, target=[0.0, 0.0, 10.0], entry=[30.0, 40.0, 90.0], cursor=[-20.0, 10.0, 30.0], frames=12,
                        output=os.path.join(output, "cine"), colour=colour, opacity=opacity, size=(384, 384))
    report["images"].extend(os.path.join("cine", os.path.basename(f)) for f in result["frames"])
    Delete(ct)
    Delete(phantom)
    return {"frames": len(result["frames"]), "movie": os.path.relpath(result["movie"], output),
            "seconds_per_frame": round(float(np.mean(result["seconds_per_frame"])), 3)}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--output", required=True)
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    LoadPlugin(args.plugin, remote=False, ns=globals())

    report = {"machine": {"cpus": os.cpu_count(), "platform": platform.platform()}, "images": []}
    for modality in ("CT", "MR"):
        phantom = StereotacticPhantom(Modality=modality, GantryTilt=0.0)
        start = time.perf_counter()
        phantom.UpdatePipeline()
        seconds = time.perf_counter() - start
        volume = servermanager.Fetch(phantom, idx=0)
        truth = servermanager.Fetch(phantom, idx=5)
        entry = {
            "modality": modality,
            "generation_seconds": round(seconds, 3),
            "volume": {"dimensions": volume.GetDimensions(), "spacing_mm": volume.GetSpacing(),
                       "origin_mm": volume.GetOrigin(),
                       "intensity_range": volume.GetPointData().GetArray("Intensity").GetRange()},
            "frame_from_scanner": field_matrix(volume.GetFieldData(), "FrameFromScanner", 4, 4).tolist(),
            "views": {},
        }
        pellets = pellets_from_truth(truth)
        entry["rods"] = sum(1 for row in range(truth.GetNumberOfRows())
                            if truth.GetColumnByName("Kind").GetValue(row) == "Rod")

        volume_png = os.path.join(args.output, "phantom_%s_volume.png" % modality.lower())
        first, per_frame = render_volume(phantom, volume_png, [512, 512])
        entry["volume_rendering"] = {"file": os.path.basename(volume_png), "size": [512, 512],
                                     "method": "ParaView Volume representation (default mapper)",
                                     "first_frame_seconds": round(first, 3),
                                     "seconds_per_frame": round(per_frame, 3)}
        report["images"].append(os.path.basename(volume_png))

        if modality == "CT":
            for port, name in enumerate(VIEWS, start=1):
                image = servermanager.Fetch(phantom, idx=port)
                P = field_matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
                errors = pellet_centroid_errors(image, pellets)
                view_entry = {"projection_matrix": P.tolist(), "visible_pellets": len(errors),
                              "max_pellet_centroid_error_px": round(max(errors.values()), 4)}
                # Radiograph display: attenuation white; the subtracted DSA with dark vessels.
                unsub = image_array(image, "Unsubtracted")
                sub = image_array(image, "Subtracted")
                unsub8 = np.clip(255.0 * unsub / max(unsub.max(), 1e-9), 0, 255).astype(np.uint8)
                sub8 = np.clip(255.0 - 255.0 * sub / max(sub.max(), 1e-9), 0, 255).astype(np.uint8)
                for kind, pixels in (("unsubtracted", unsub8), ("subtracted", sub8)):
                    path = os.path.join(args.output, "angiogram_%s_%s.png" % (name, kind))
                    write_png(path, pixels)
                    view_entry[kind] = os.path.basename(path)
                    report["images"].append(os.path.basename(path))
                entry["views"][name] = view_entry
            # Stereo pairs side by side (left eye left), for crossed or parallel viewing.
            for direction in ("PA", "LAT"):
                left = image_array(servermanager.Fetch(phantom, idx=1 + VIEWS.index(direction + "_Left")), "Subtracted")
                right = image_array(servermanager.Fetch(phantom, idx=1 + VIEWS.index(direction + "_Right")), "Subtracted")
                top = max(left.max(), right.max(), 1e-9)
                pair = np.hstack([left, np.full((left.shape[0], 16), 0.0), right])
                pixels = np.clip(255.0 - 255.0 * pair / top, 0, 255).astype(np.uint8)
                path = os.path.join(args.output, "stereo_%s_subtracted.png" % direction)
                write_png(path, pixels)
                report["images"].append(os.path.basename(path))
        entry["frame_localization"] = localization_demo(phantom, modality, args.output, report)
        report[modality] = entry
        Delete(phantom)

    report["tilt_correction"] = tilt_correction_demo(args.output, report)
    report["angiogram_rendering"] = angiogram_rendering_demo(args.output, report)
    report["rendering_psf"] = psf_demo(args.output, report)
    report["cine"] = cine_demo(args.output, report)

    with open(os.path.join(args.output, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    print("AngioFusion demo: wrote %d images and report.json to %s" % (len(report["images"]), args.output))
    for modality in ("CT", "MR"):
        e = report[modality]
        print("  %s phantom %s voxels in %.2f s; ParaView volume rendering %.0f ms/frame" % (
            modality, "x".join(map(str, e["volume"]["dimensions"])), e["generation_seconds"],
            1000 * e["volume_rendering"]["seconds_per_frame"]))
    for name, v in report["CT"]["views"].items():
        print("  %s: %d pellets, worst centroid error %.4f px" % (name, v["visible_pellets"],
                                                                   v["max_pellet_centroid_error_px"]))
    for modality in ("CT", "MR"):
        fl = report[modality]["frame_localization"]
        print("  %s frame localisation in %.3f s: %d sections, residual %.3f mm, frame within %.3f mm / %.4f deg" % (
            modality, fl["seconds"], fl["sections_used"], fl["rms_residual_mm"], fl["frame_error_mm"],
            fl["frame_error_degrees"]))
    tc = report["tilt_correction"]
    print("  20 degree tilt corrected in %.3f s (tilt found %.3f), resampled to 1 mm in %.3f s" % (
        tc["tilt_correction_seconds"], tc["corrected_tilt_degrees"], tc["isotropic_resample_seconds"]))
    ar = report["angiogram_rendering"]
    for name, v in ar["views"].items():
        print("  %s through its recovered camera: warp %.2f s, heated %.2f s, shaded %.2f s; pellets and vessel "
              "joints within %.3f px of the angiogram" % (name, v["warp_seconds"], v["heated_object_seconds"],
                                                          v["shaded_seconds"], v["max_overlay_error_px"]))
    print("  real head CT: warp %.2f s, heated %.2f s, shaded %.2f s" % (
        ar["head_ct"]["warp_seconds"], ar["head_ct"]["Colour Opacity"], ar["head_ct"]["Shaded"]))
    ps = report["rendering_psf"]["summary"]
    print("  rendering PSF (one voxel per pixel, turned 20/30/40 degrees, the default antialiasing) in %.1f s: FWHM %.2f / %.2f px, "
          "3 dB %.2f / %.2f cycles/px" % (report["rendering_psf"]["seconds"], *ps["FWHM, direct (px)"],
                                          *ps["3 dB point, MTF of the PSF (cycles/px)"]))
    print("  cine-loop: %d frames, %.2f s per frame, %s" % (report["cine"]["frames"], report["cine"]["seconds_per_frame"],
                                                           report["cine"]["movie"]))


if __name__ == "__main__":
    main()
