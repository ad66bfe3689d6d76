"""Over Projection on Perspective Pyramid outputs: a single voxel's additive image is centred on P X
(within 0.05 px); the additive and colour-opacity images of the phantom CT equal an independent
numpy composite of the pyramid with ParaView's transfer functions; a change of transfer function
or mode re-renders without warping the volume again; 1 and 2 threads give the same image; a
two-variable table has min(TableSize, 512) entries a side; bad input is refused with
a message."""
import builtins

import numpy as np
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_measure import camera_table, field_matrix, image_from_array, source_of as producer

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()


def table_camera(P, size=(512, 512)):
    return producer(camera_table(P, size))


def image_of(proxy):
    data = servermanager.Fetch(proxy)
    e = data.GetExtent()
    a = vtk_to_numpy(data.GetPointData().GetArray("Rendering"))
    return a.reshape(e[3] - e[2] + 1, e[1] - e[0] + 1, -1), e


phantom = StereotacticPhantom(Modality="CT", NumberOfSlices=40, SliceSpacing=3.0, SliceThickness=3.0,
                              DetectorSubsamples=1)
P = field_matrix(servermanager.Fetch(phantom, idx=1).GetFieldData(), "ProjectionMatrix", 3, 4)

# 1. One voxel of 1 near the frame centre: the additive image's centroid is P X of its centre.
values = np.zeros(21 ** 3, dtype=np.float32)
values[13 * 441 + 8 * 21 + 11] = 1.0
voxel = image_from_array(values, (1.0, 1.0, 1.0), (-10.3, -9.7, -10.1), name="Voxel", dimensions=(21, 21, 21))
centre = np.array([-10.3 + 11, -9.7 + 8, -10.1 + 13])
pyramid = PerspectivePyramid(Input=producer(voxel), Camera=table_camera(P), Interpolation="Cubic B-Spline",
                             SliceSpacing=0.25, FillWithMinimum=1)
image, e = image_of(OverProjection(Input=pyramid, Mode="Additive"))
w = image[..., 0]
vv, uu = np.mgrid[e[2]:e[3] + 1, e[0]:e[1] + 1]
h = P @ np.r_[centre, 1.0]
error = np.hypot((w * uu).sum() / w.sum() - h[0] / h[2], (w * vv).sum() / w.sum() - h[1] / h[2])
print("single voxel: additive centroid %.4f px from P X" % error)
checks.expect(error < 0.05, "a single voxel's additive image is centred on P X (%.4f px)" % error)

# 2. The phantom CT against numpy: additive sums and colour-opacity over, pixel by pixel.
localized = FrameLocalization(Input=phantom)
pyramid = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1), SliceSpacing=2.0)
pyr = servermanager.Fetch(pyramid)
pe = pyr.GetExtent()
samples = vtk_to_numpy(pyr.GetPointData().GetScalars()).reshape(pe[5] + 1, pe[3] - pe[2] + 1, pe[1] - pe[0] + 1)
Pn = field_matrix(pyr.GetFieldData(), "ProjectionMatrix", 3, 4)
depths = vtk_to_numpy(pyr.GetFieldData().GetArray("PyramidDepths"))
step = depths[0] - depths[1]
Minv = np.linalg.inv(Pn[:, :3])
ctf = GetColorTransferFunction("ImageScalars")
ctf.ApplyPreset("Black-Body Radiation", True)
ctf.RescaleTransferFunction(-200.0, 2000.0)
otf = GetOpacityTransferFunction("ImageScalars")
otf.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.01, 0.5, 0.0, 2000.0, 0.2, 0.5, 0.0]
additive = OverProjection(Input=pyramid, Mode="Additive", AdditiveOffset=1000.0)
colour = OverProjection(Input=pyramid, Mode="Colour Opacity", ColorTransferFunction=ctf,
                        OpacityTransferFunction=otf, TableSize=4096)
sigma = vtk_to_numpy(pyr.GetFieldData().GetArray("AntialiasingSigma"))[0]
text = captured_messages(lambda: additive.UpdatePipeline())
add_image, _ = image_of(additive)
col_image, _ = image_of(colour)
# Slices farther apart than a voxel (2 mm over 1 mm) are not low-passed along the rays: that made
# every mode less accurate (Benchmarks.md). So the default pyramid here is sharp, and its
# radiograph says nothing.
print("2 mm slices: the pyramid's antialiasing sigma %.3f mm" % sigma)
checks.expect(sigma == 0.0 and "Antialiasing to Off" not in text,
              "2 mm slices are not low-passed along the rays (sigma %.3f; %s)" % (sigma, text[:300]))
# A radiograph of a pyramid whose antialiasing blurred the volume (Gaussian antialiasing, every
# fourth pixel: footprints coarse against the voxels): told to turn it off, as it only loses
# accuracy there; the same pyramid composited over, or a sharp one, is not.
blurred = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1), SliceSpacing=2.0, PixelStep=4,
                             Antialiasing="Gaussian")
blurred.UpdatePipeline()
blur = vtk_to_numpy(servermanager.Fetch(blurred).GetFieldData().GetArray("AntialiasingSigma"))[0]
text = captured_messages(lambda: OverProjection(Input=blurred, Mode="Additive", AdditiveOffset=1000.0).UpdatePipeline())
print("Gaussian antialiasing at pixel step 4: sigma %.3f mm" % blur)
checks.expect(blur > 0.25 and "Antialiasing to Off for radiographs" in text,
              "Additive over a low-passed pyramid warns to turn its antialiasing off (%s)" % text[:300])
sharp = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1), SliceSpacing=2.0, Antialiasing="Off")
quiet = captured_messages(lambda: OverProjection(Input=sharp, Mode="Additive", AdditiveOffset=1000.0).UpdatePipeline())
quiet += captured_messages(lambda: OverProjection(Input=blurred, Mode="Colour Opacity", ColorTransferFunction=ctf,
                                                  OpacityTransferFunction=otf).UpdatePipeline())
checks.expect("Antialiasing to Off" not in quiet,
              "no such warning without the low-pass or for an over mode (%s)" % quiet[:300])
c_obj, o_obj = ctf.GetClientSideObject(), otf.GetClientSideObject()
rng = np.random.default_rng(2)
worst_add, worst_col = 0.0, 0.0
for trial in range(40):
    jj, ii = rng.integers(0, samples.shape[1]), rng.integers(0, samples.shape[2])
    ds = step * np.linalg.norm(Minv @ np.array([pe[0] + ii, pe[2] + jj, 1.0]))
    ray = samples[:, jj, ii].astype(float)
    expected = ((ray + 1000.0) * ds).sum()
    worst_add = max(worst_add, abs(add_image[jj, ii, 0] - expected) / max(1.0, abs(expected)))
    C, A = np.zeros(3), 0.0
    for s in ray:  # back to front: k = 0 is the farthest
        alpha = min(1.0, max(0.0, o_obj.GetValue(s)))
        a = 1.0 - (1.0 - alpha) ** (ds / 1.0)
        rgb = [0.0, 0.0, 0.0]
        c_obj.GetColor(s, rgb)
        C = np.array(rgb) * a + (1.0 - a) * C
        A = a + (1.0 - a) * A
    worst_col = max(worst_col, np.abs(col_image[jj, ii, :3] - C).max(), abs(col_image[jj, ii, 3] - A))
print("phantom CT vs numpy: additive %.2e (relative), colour-opacity %.2e" % (worst_add, worst_col))
checks.expect(worst_add < 1e-5, "the additive image is the line integral of the pyramid (%.2e)" % worst_add)
# A radiograph integrates the volume alone: whatever the warp writes around it (the volume's
# minimum by default, or another outside value) adds nothing.
filled = {}
for fill in (0.0, -5000.0):
    outside = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1), SliceSpacing=2.0,
                                 FillWithMinimum=0, OutsideValue=fill)
    filled[fill], _ = image_of(OverProjection(Input=outside, Mode="Additive", AdditiveOffset=1000.0))
fill_change = np.abs(filled[0.0] - filled[-5000.0]).max() / np.abs(filled[0.0]).max()
default_change = np.abs(filled[0.0] - add_image).max() / np.abs(add_image).max()
print("additive with outside values 0 and -5000: largest difference %.2e; against the default fill %.2e"
      % (fill_change, default_change))
checks.expect(fill_change == 0.0 and default_change == 0.0,
              "the radiograph does not depend on the outside fill (%.2e, %.2e)" % (fill_change, default_change))
# The filter interpolates a 4096-entry table; numpy evaluates the functions exactly.
checks.expect(worst_col < 2e-3, "colour-opacity matches numpy's back-to-front over (%.2e)" % worst_col)

# 3. A new transfer function or mode re-renders; the pyramid is not warped again.
runs = {"pyramid": 0, "render": 0}
pyramid.GetClientSideObject().AddObserver("StartEvent", lambda *a: runs.__setitem__("pyramid", runs["pyramid"] + 1))
colour.GetClientSideObject().AddObserver("StartEvent", lambda *a: runs.__setitem__("render", runs["render"] + 1))
otf.Points = [-200.0, 0.0, 0.5, 0.0, 300.0, 0.0, 0.5, 0.0, 2000.0, 0.5, 0.5, 0.0]
colour.UpdatePipeline()
colour.Mode = "Shaded"
colour.UpdatePipeline()
print("after a transfer-function and a mode change: pyramid ran %d times, the rendering %d"
      % (runs["pyramid"], runs["render"]))
checks.expect(runs["render"] == 2 and runs["pyramid"] == 0,
              "a transfer function or mode change re-renders only (pyramid %d, render %d)" % (runs["pyramid"], runs["render"]))

# 3b. A pixel step: every second pixel's ray, the rendering interpolated back onto every pixel.
coarse_pyramid = PerspectivePyramid(Input=localized, Camera=OutputPort(phantom, 1), SliceSpacing=2.0, PixelStep=2)
cp = servermanager.Fetch(coarse_pyramid)
checks.expect(tuple(cp.GetSpacing()) == (2.0, 2.0, 1.0), "a pixel-step-2 pyramid has spacing 2 2 1 (%s)" % (cp.GetSpacing(),))
checks.expect(cp.GetFieldData().GetArray("PixelStep").GetValue(0) == 2, "the pyramid records its PixelStep")
P_fine = vtk_to_numpy(pyr.GetFieldData().GetArray("ProjectionMatrix")).reshape(3, 4)
P_coarse = vtk_to_numpy(cp.GetFieldData().GetArray("ProjectionMatrix")).reshape(3, 4)
checks.expect(np.allclose(P_fine, P_coarse), "its ProjectionMatrix stays the detector's camera")
checks.expect(cp.GetNumberOfPoints() < 0.3 * pyr.GetNumberOfPoints(),
              "a pixel step of 2 models about a quarter of the samples (%d vs %d)" % (cp.GetNumberOfPoints(), pyr.GetNumberOfPoints()))
coarse_colour = OverProjection(Input=coarse_pyramid, Mode="Colour Opacity", ColorTransferFunction=ctf,
                               OpacityTransferFunction=otf, TableSize=4096)
fine_colour = OverProjection(Input=pyramid, Mode="Colour Opacity", ColorTransferFunction=ctf,
                             OpacityTransferFunction=otf, TableSize=4096)
fine_image, fe = image_of(fine_colour)
coarse_image, ce = image_of(coarse_colour)
checks.expect(ce[0] <= fe[0] and ce[1] >= fe[1] and ce[2] <= fe[2] and ce[3] >= fe[3] and ce[1] - fe[1] < 2,
              "the stepped rendering covers the same detector pixels (%s vs %s)" % (ce, fe))

# A detector smaller than the volume's projection, of even width and height: the last ray of each
# stepped row and column lies one pixel beyond it, the rendering ends on its last pixel (announced
# and produced alike).
small = PerspectivePyramid(Input=localized, Camera=table_camera(P_fine, (300, 256)), SliceSpacing=2.0, PixelStep=2)
small_colour = OverProjection(Input=small, Mode="Colour Opacity", ColorTransferFunction=ctf,
                              OpacityTransferFunction=otf)
small_colour.UpdatePipeline()
announced = small_colour.GetDataInformation().GetExtent()
produced = servermanager.Fetch(small_colour).GetExtent()
stepped = servermanager.Fetch(small).GetExtent()
print("pixel step 2 on a 300 x 256 detector: pyramid rays to u %d, v %d; rendering %s, announced %s"
      % (2 * stepped[1], 2 * stepped[3], produced, announced))
checks.expect(2 * stepped[1] == 300 and 2 * stepped[3] == 256, "the last rays lie beyond the detector here")
checks.expect(produced[1] == 299 and produced[3] == 255 and tuple(announced[:4]) == tuple(produced[:4]),
              "the stepped rendering never leaves the detector (%s, announced %s)" % (produced, announced))


def shifted_rms(du, dv):
    """RMS of the stepped rendering, moved by (du, dv) pixels, against the every-pixel one."""
    y0, x0 = fe[2] - ce[2] + dv + 2, fe[0] - ce[0] + du + 2
    inner = fine_image[2:-2, 2:-2]
    part = coarse_image[y0:y0 + inner.shape[0], x0:x0 + inner.shape[1]]
    return np.sqrt((np.abs(part - inner).max(axis=2) ** 2).mean())


step_rms = shifted_rms(0, 0)
print("pixel step 2 vs every pixel: RMS %.4f, %d vs %d samples" % (step_rms, cp.GetNumberOfPoints(), pyr.GetNumberOfPoints()))
checks.expect(step_rms < 0.03, "the pixel-step-2 rendering is the every-pixel one within RMS 0.03 (%.4f)" % step_rms)
moved = [shifted_rms(du, dv) for du, dv in ((1, 0), (-1, 0), (0, 1), (0, -1))]
checks.expect(step_rms < 0.8 * min(moved), "registered to the pixel: RMS %.4f unmoved, %s a pixel off"
              % (step_rms, ", ".join("%.4f" % m for m in moved)))
fine_colour.Preintegrated = 1
integrated_image, _ = image_of(fine_colour)
pre_rms = np.sqrt((np.abs(integrated_image - fine_image).max(axis=2) ** 2).mean())
print("pre-integrated vs sampled slices: RMS %.4f" % pre_rms)
checks.expect(0 < pre_rms < 0.05, "Preintegrated changes the classification, slightly (%.4f)" % pre_rms)
Delete(fine_colour)
Delete(coarse_colour)
Delete(coarse_pyramid)

# 4. One and two threads: the same image.
def shaded_by_threads(**properties):
    """The Shaded rendering of the pyramid with 1 and then 2 threads."""
    images = []
    for threads in (1, 2):
        vtkSMPTools.Initialize(threads)
        shaded = OverProjection(Input=pyramid, Mode="Shaded", ColorTransferFunction=ctf, OpacityTransferFunction=otf,
                                **properties)
        images.append(image_of(shaded)[0].copy())
        Delete(shaded)
    vtkSMPTools.Initialize(2)
    return images


by_pyramid = shaded_by_threads()
checks.expect(np.array_equal(by_pyramid[0], by_pyramid[1]), "1 and 2 threads give the same shaded image")
by_pyramid = by_pyramid[1]

# 4b. Shaded with the gradients of the volume the pyramid was warped from (SourceVolume): the
# pyramid records that volume's grid, the rendering uses it, threads still agree.
grid = vtk_to_numpy(pyr.GetFieldData().GetArray("VolumeGrid")).ravel()
volume_data = servermanager.Fetch(localized)
checks.expect(grid.size == 18 and [int(g) for g in grid[:3]] == list(volume_data.GetDimensions()),
              "the pyramid records its volume's grid (%s)" % grid[:3])
by_volume = shaded_by_threads(SourceVolume=localized)
checks.expect(np.array_equal(by_volume[0], by_volume[1]), "1 and 2 threads give the same image with SourceVolume")
gradient_rms = np.sqrt((np.abs(by_volume[0] - by_pyramid).max(axis=2) ** 2).mean())
print("shaded, volume gradients vs pyramid differences: RMS %.4f" % gradient_rms)
checks.expect(0 < gradient_rms < 0.08, "the volume's gradients shade like the pyramid's, not identically (%.4f)"
              % gradient_rms)
checks.expect(np.abs(by_volume[0][..., 3] - by_pyramid[..., 3]).max() < 1e-6,
              "gradients from the volume change the shading only, not the opacity")


# 5. A label mask warped with a Feather is a matte: a sphere mask (1 inside 60 mm of the head's
# centre) warped by the same camera with a 5 mm FWHM feather keeps what a feathered sphere matte
# of the same size keeps.
def derived_volume(code, name="Mask"):
    """A volume on the localised CT's grid whose scalars `code` computes as `values` (numpy, z, y,
    x order) from X, the frame mm of every voxel, and first, the CT's own values."""
    return ProgrammableFilter(Input=localized, OutputDataSetType="vtkImageData", Script="""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
out = self.GetOutput(); out.ShallowCopy(self.GetInput())
nx, ny, nz = out.GetDimensions()
o, s = np.array(out.GetOrigin()), np.array(out.GetSpacing())
D = np.array([[out.GetDirectionMatrix().GetElement(r, c) for c in range(3)] for r in range(3)])
kk, jj, ii = np.mgrid[0:nz, 0:ny, 0:nx]
X = np.stack([ii * s[0], jj * s[1], kk * s[2]], -1) @ D.T + o
first = vtk_to_numpy(self.GetInput().GetPointData().GetScalars()).reshape(nz, ny, nx)
%s
a = numpy_to_vtk(np.asarray(values, dtype=np.float32).ravel(), deep=1); a.SetName("%s")
out.GetPointData().SetScalars(a)""" % (code, name))


mask_volume = derived_volume(
    "values = np.linalg.norm(X - np.array([0.0, 0.0, 5.0]), axis=-1) <= 60.0")
mask_pyramid = PerspectivePyramid(Input=mask_volume, Camera=OutputPort(phantom, 1), SliceSpacing=2.0, Feather=5.0,
                                  FillWithMinimum=0)
masked = OverProjection(Input=pyramid, Mask=mask_pyramid, MaskMode="In", Mode="Colour Opacity",
                        ColorTransferFunction=ctf, OpacityTransferFunction=otf)
matted = OverProjection(Input=pyramid, Matte="In", MatteFeather=5.0, Mode="Colour Opacity",
                        ColorTransferFunction=ctf, OpacityTransferFunction=otf)
matted.MatteShape = "Sphere"
matted.MatteShape.Center = [0.0, 0.0, 5.0]
matted.MatteShape.Radius = 60.0
colour.Mode = "Colour Opacity"
unmasked, _ = image_of(colour)
a_mask, _ = image_of(masked)
a_matte, _ = image_of(matted)
gap = np.abs(a_mask - a_matte).max(axis=2)
print("mask (feathered label volume) vs sphere matte: RMS %.4f, 99th percentile %.4f, largest %.4f; unmasked differs by %.3f"
      % (np.sqrt((gap ** 2).mean()), np.percentile(gap, 99), gap.max(), np.abs(unmasked - a_matte).max()))
# The label mask is sampled on the pyramid's grid, the matte is analytic: they differ most where the
# feather crosses a voxel (0.03 measured); a sphere in the wrong place differs by up to 1.
checks.expect(np.sqrt((gap ** 2).mean()) < 0.01 and gap.max() < 0.1 and np.abs(unmasked - a_matte).max() > 0.2,
              "a feathered label mask keeps what the feathered sphere matte keeps (RMS %.4f, worst %.4f)"
              % (np.sqrt((gap ** 2).mean()), gap.max()))

# 5b. A box matte placed by ParaView's Box (position, rotation, length) keeps what a box label mask
# of the same frame box keeps: a 90 x 60 x 70 mm box turned 25 degrees about z.
box_volume = derived_volume("""
c, t = np.cos(np.radians(25.0)), np.sin(np.radians(25.0))
R = np.array([[c, -t, 0.0], [t, c, 0.0], [0.0, 0.0, 1.0]])   # box axes: the columns
local = (X - np.array([-40.0, -30.0, -30.0])) @ R              # from the box's corner
values = np.all((local >= 0) & (local <= np.array([90.0, 60.0, 70.0])), axis=-1)""")
box_mask = PerspectivePyramid(Input=box_volume, Camera=OutputPort(phantom, 1), SliceSpacing=2.0, Feather=3.0,
                              FillWithMinimum=0)
box_masked = OverProjection(Input=pyramid, Mask=box_mask, MaskMode="In", Mode="Colour Opacity",
                            ColorTransferFunction=ctf, OpacityTransferFunction=otf)
box_matted = OverProjection(Input=pyramid, Matte="In", MatteFeather=3.0, Mode="Colour Opacity",
                            ColorTransferFunction=ctf, OpacityTransferFunction=otf)
box_matted.MatteShape = "Box"
box_matted.MatteShape.UseReferenceBounds = 0
box_matted.MatteShape.Position = [-40.0, -30.0, -30.0]
box_matted.MatteShape.Rotation = [0.0, 0.0, 25.0]
box_matted.MatteShape.Length = [90.0, 60.0, 70.0]
b_mask, _ = image_of(box_masked)
b_matte, _ = image_of(box_matted)
gap = np.abs(b_mask - b_matte).max(axis=2)
print("box mask vs ParaView Box matte: RMS %.4f, 99th percentile %.4f, largest %.4f; unmasked differs by %.3f"
      % (np.sqrt((gap ** 2).mean()), np.percentile(gap, 99), gap.max(), np.abs(unmasked - b_matte).max()))
# At the turned box's edges and corners the voxelised label mask and the analytic box differ by a
# large part of the feather's step (0.45 measured at the worst pixel, RMS 0.012, over the 2 mm
# slices of a pyramid that is not low-passed along its rays), so the RMS is the contract there;
# the worst-pixel bound still catches a box moved or turned by a voxel's worth.
checks.expect(np.sqrt((gap ** 2).mean()) < 0.015 and gap.max() < 0.5 and np.abs(unmasked - b_matte).max() > 0.2,
              "a turned box matte keeps what the same box as a label mask keeps (RMS %.4f, worst %.4f)"
              % (np.sqrt((gap ** 2).mean()), gap.max()))

# 6. Material fractions: the opacity mixes linearly between neighbouring materials, so the
# accumulated opacity equals that of an opacity map through the same points.
materials = OverProjection(Input=pyramid, Mode="Opacity Only", Classification="Materials", TableSize=4096)
points = [-1000.0, 0.0, -100.0, 0.005, 40.0, 0.01, 1000.0, 0.3]
same = GetOpacityTransferFunction("MaterialCheck")
same.Points = [x for v, a in zip(points[::2], points[1::2]) for x in (v, a, 0.5, 0.0)]
grey = GetColorTransferFunction("MaterialCheck")
grey.RescaleTransferFunction(-1000.0, 1000.0)
through_map = OverProjection(Input=pyramid, Mode="Opacity Only", ColorTransferFunction=grey,
                             OpacityTransferFunction=same, TableSize=4096)
a_materials, _ = image_of(materials)
a_map, _ = image_of(through_map)
print("materials vs the same opacity map: largest opacity difference %.2e" % np.abs(a_materials[..., 3] - a_map[..., 3]).max())
checks.expect(np.abs(a_materials[..., 3] - a_map[..., 3]).max() < 1e-3 and a_materials[..., 3].max() > 0.5,
              "the material classification's opacity is the mixture of the materials'")

# 6b. Two variables (thesis 4.1.5): a second volume warped by the same camera. Materials that pair
# up along the second variable classify by the first alone, so the rendering is the one-variable
# material classification's; a second volume must be there and be of the same extent.
second_volume = derived_volume("values = 40.0 * np.sin(first.astype(np.float32) / 97.0)", "T2")
second_pyramid = PerspectivePyramid(Input=second_volume, Camera=OutputPort(phantom, 1), SliceSpacing=2.0)
one_variable = [-1000.0, 0.0, 0.0, 0.0, 0.0, 40.0, 1.0, 0.5, 0.2, 0.02, 1000.0, 1.0, 1.0, 1.0, 0.3]
paired = [x for m in range(3) for v in (-50.0, 50.0)
          for x in (one_variable[5 * m], v) + tuple(one_variable[5 * m + 1:5 * m + 5])]
by_one = OverProjection(Input=pyramid, Mode="Colour Opacity", Classification="Materials",
                        Materials=one_variable, TableSize=512)
by_two = OverProjection(Input=pyramid, SecondVariable=second_pyramid, Mode="Colour Opacity",
                        Classification="Two-Variable Materials", TwoVariableMaterials=paired, TableSize=512)
i_one, _ = image_of(by_one)
i_two, _ = image_of(by_two)
gap = np.abs(i_one - i_two).max()
print("two variables paired along the second vs one variable: largest difference %.2e" % gap)
# The two tables sample the same mixture over different ranges (512 entries a side over the data's
# range, 512 over the materials'): they differ by their interpolation, within 4e-3 (2.9e-3 measured
# on the sharp 2 mm pyramid; below 2e-3 on the one that was low-passed along its rays).
checks.expect(gap < 4e-3 and i_one[..., 3].max() > 0.3,
              "two-variable materials that only the first separates render as the one-variable ones (%.2e)" % gap)
# A material between the pairs at the second variable's high end changes the image where the
# second variable is high: the second variable is read.
by_two.TwoVariableMaterials = paired + [0.0, 50.0, 0.0, 1.0, 0.0, 0.2]
i_three, _ = image_of(by_two)
checks.expect(np.abs(i_three - i_one).max() > 0.05, "a third material in the plane shows in the image")
# A two-variable table has min(TableSize, 512) entries a side, as the property says: a larger
# TableSize (the default 1024 included) renders as 512 and is no correction to warn about.
capped = OverProjection(Input=pyramid, SecondVariable=second_pyramid, Mode="Colour Opacity",
                        Classification="Two-Variable Materials", TwoVariableMaterials=paired, TableSize=4096)
text = captured_messages(lambda: capped.UpdatePipeline())
checks.expect("Warning" not in text and "ERROR" not in text,
              "a TableSize above 512 for two variables renders without a message: %r" % text[-300:])
i_capped, _ = image_of(capped)
checks.expect(np.array_equal(i_capped, i_two), "a two-variable table of TableSize 4096 is the one of TableSize 512")
uncapped = OverProjection(Input=pyramid, SecondVariable=second_pyramid, Mode="Colour Opacity",
                          Classification="Two-Variable Materials", TwoVariableMaterials=paired)
text = captured_messages(lambda: uncapped.UpdatePipeline())
checks.expect("Warning" not in text, "the default TableSize for two variables is not reported: %r" % text[-300:])
Delete(capped)
Delete(uncapped)

# 7. Voxels with no value (NaN, as a file's blank or a filter's undefined value): every mode and
# classification renders them as the table's lowest value, never an index off the table (the
# general compositing's classification took a NaN as an index: the core test of the same case,
# OverCompositing.SamplesWithNoValue..., crashed on it).
holed = derived_volume("values = np.where(np.linalg.norm(X - np.array([10.0, 0.0, 5.0]), axis=-1) < 15.0, "
                       "np.nan, first)", name="ImageScalars")
holed_pyramid = PerspectivePyramid(Input=holed, Camera=OutputPort(phantom, 1), SliceSpacing=2.0)
holed_settings = [("Colour Opacity", {}), ("Colour Opacity", {"Preintegrated": 1}), ("Shaded", {}),
                  ("Gradient", {}), ("Colour Opacity", {"Classification": "Two-Variable Materials",
                                                       "SecondVariable": holed_pyramid,
                                                       "TwoVariableMaterials": paired})]
for mode, extra in holed_settings:
    f = OverProjection(Input=holed_pyramid, Mode=mode, ColorTransferFunction=ctf, OpacityTransferFunction=otf, **extra)
    text = captured_messages(lambda: f.UpdatePipeline())
    img, _ = image_of(f)
    lit = float(np.mean(img[..., 3] > 0.01))
    print("NaN voxels, %s %s: finite %s, %.0f %% of pixels drawn" % (mode, sorted(extra), np.isfinite(img).all(), 100 * lit))
    checks.expect("ERROR" not in text and np.isfinite(img).all() and lit > 0.1,
                  "NaN voxels render in %s %s (%s)" % (mode, sorted(extra), text[-200:]))
    Delete(f)


# 8. Bad input.
def fails_with(what, words, **properties):
    f = OverProjection(**properties)
    text = captured_messages(lambda: f.UpdatePipeline())
    checks.expect("ERROR" in text and builtins.all(w in text for w in words),
                  "%s: expected an error naming %r, got %r" % (what, words, text[-300:]))
    Delete(f)


fails_with("a volume that is not a pyramid", ["Perspective Pyramid output"], Input=localized)
vector = ProgrammableFilter(Input=pyramid, Script="""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
out = self.GetOutput(); out.ShallowCopy(self.GetInput())
a = numpy_to_vtk(np.zeros((out.GetNumberOfPoints(), 3), dtype=np.float32), deep=1); a.SetName("V")
out.GetPointData().SetScalars(a)""")
fails_with("a three-component array", ["one-component"], Input=vector)
fails_with("one material", ["two or more materials"], Input=pyramid, Classification="Materials",
           Materials=[40.0, 1.0, 0.0, 0.0, 0.1])
flat_box = OverProjection(Input=pyramid, Matte="In", Mode="Colour Opacity")
flat_box.MatteShape = "Box"
flat_box.MatteShape.UseReferenceBounds = 0
flat_box.MatteShape.Length = [0.0, 60.0, 70.0]
text = captured_messages(lambda: flat_box.UpdatePipeline())
checks.expect("ERROR" in text and "singular" in text, "a box matte of zero length: %r" % text[-200:])
Delete(flat_box)
fails_with("two variables without the second", ["SecondVariable"], Input=pyramid,
           Classification="Two-Variable Materials")
fails_with("a second variable of another extent", ["same extent"], Input=pyramid,
           Classification="Two-Variable Materials",
           SecondVariable=PerspectivePyramid(Input=second_volume, Camera=OutputPort(phantom, 2), SliceSpacing=2.0))
fails_with("two-variable materials on one centre", ["centre"], Input=pyramid, SecondVariable=second_pyramid,
           Classification="Two-Variable Materials", TwoVariableMaterials=[0, 0, 1, 1, 1, 0.1, 0, 0, 1, 1, 1, 0.2])
fails_with("a source volume that is not the pyramid's", ["not the volume the pyramid was warped from"],
           Input=pyramid, Mode="Shaded", SourceVolume=producer(voxel))
fails_with("a mask of another extent", ["same extent"], Input=pyramid, MaskMode="In",
           Mask=PerspectivePyramid(Input=mask_volume, Camera=OutputPort(phantom, 2), SliceSpacing=2.0))
checks.finish()
