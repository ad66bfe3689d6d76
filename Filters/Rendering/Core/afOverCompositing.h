/**
 * @file afOverCompositing.h
 * @brief Composites a perspective pyramid along its depth axis with the "over" operator: the
 * angiogram-matched rendering of a volume.
 *
 * Each pixel's ray crosses the pyramid's slices at the depths z_k; the segment a slice stands for
 * is ds = dz |M^-1 [u, v, 1]| mm (dz the depth step, |.| the ray's length per unit depth). With
 * premultiplied colour, slices composited from back to front give
 *
 *   C <- c_k a_k + (1 - a_k) C,   A <- a_k + (1 - a_k) A,
 *
 * which is evaluated front to back (the same sum, C += T c_k a_k, T *= 1 - a_k), stopping when the
 * transmittance T falls below TerminationTransmittance. The classification is continuous: a table
 * of colour and opacity over the scalar range; the opacity a of an entry is given per UnitDistance
 * mm and held as its extinction tau = -ln(1 - a), colour and extinction interpolated linearly
 * between entries, and a segment's opacity is a_k = 1 - exp(-tau ds / UnitDistance) (exactly
 * 1 - (1 - a)^(ds / UnitDistance) at the entries). Mattes and the surface strength scale tau: the
 * amount of material, as the thesis's mattes scale the material fractions.
 *
 * Modes:
 * - Additive: the line integral of (scalar + AdditiveOffset) ds, one component (a radiograph),
 *   over the samples inside the volume when its grid is given (AdditiveVolume): a radiograph
 *   integrates the volume alone, not the fill the warp wrote around it;
 * - OpacityOnly: the accumulated opacity A, as grey (R = G = B = A);
 * - ColourOpacity: premultiplied RGBA;
 * - Gradient: the extinction weighted by the surface strength min(1, |grad f| / GradientScale),
 *   the "refractive index" rendering that shows boundaries;
 * - Shaded: colour times ambient + diffuse |N.L| + specular |N.H|^n for each light (N the gradient
 *   direction, two-sided), the light at the viewer by default.
 *
 * Gradients are estimated from the pyramid's samples of the original data (not the classified
 * volume) by central differences in pyramid index space, turned into frame mm by the pyramid's
 * Jacobian: grad_X f = M^T D^-T (df/di, df/dj, df/dk) with D = [[z, 0, -dz i], [0, z, -dz j],
 * [0, 0, -dz]].
 *
 * Pre-integrated classification (Preintegrated): the scalar is taken as linear between two
 * neighbouring slices and the segment between them classified as a whole, so that a transfer
 * function's narrow peaks are not missed between slices. With I(t) = int_0^t tau and
 * J_c(t) = int_0^t c tau (t the table index, tau linear between entries), a segment from scalar
 * t_f (front) to t_b (back) gets the mean extinction (I(t_b) - I(t_f)) / (t_b - t_f) and the mean
 * colour (J_c(t_b) - J_c(t_f)) / (I(t_b) - I(t_f)) (Engel, Kraus and Ertl 2001, without the
 * attenuation inside one segment); close values fall back to the segment's mid value. Mattes and
 * the mask weigh a segment by the mean of their factors at its two ends; the surface strength and
 * the shading are those of its back sample.
 *
 * Mattes (afMatte.h) multiply the extinction ("in": inside the shape; "out": outside it),
 * feathered by a Gaussian edge of the given FWHM; a depth ramp multiplies the colour (depth
 * cueing). Every pixel depends only on its own ray, so any split of the rows over threads gives the
 * same image. CompositeRows's phases by mode are in afCompositeRows.h.
 */
#pragma once

#include "afMaterialClassification.h"
#include "afMatte.h"
#include "afPerspectivePyramid.h"
#include "afVolumeGradients.h"

#include <cstddef>
#include <string>
#include <vector>

namespace af
{
enum class CompositeMode
{
  Additive = 0,
  OpacityOnly = 1,
  ColourOpacity = 2,
  Gradient = 3,
  Shaded = 4
};

const char* CompositeModeName(CompositeMode mode);

struct CompositeLight
{
  bool AtViewer = true;         ///< along each ray, towards the source
  Vec3 Direction = Vec3::UnitZ(); ///< frame axes, towards the light (when not at the viewer)
  double Intensity = 1.0;
};

struct CompositeParams
{
  CompositeMode Mode = CompositeMode::ColourOpacity;
  TransferTable Table;
  double AdditiveOffset = 0.0;
  /// Additive: the grid of the volume the pyramid was warped from (none while its Dimensions are
  /// 0). A sample then counts only where the warp read the volume (SampleInsideVolume), not where
  /// it wrote the fill.
  GridGeometry AdditiveVolume;
  bool AdditiveEndsAtOuterSamples = false; ///< the pyramid's EndAtOuterSamples
  double GradientScale = 0.0; ///< units per mm at full strength; 0: half the largest gradient
  double Ambient = 0.25, Diffuse = 0.75, Specular = 0.0, SpecularPower = 20.0;
  std::vector<CompositeLight> Lights = { CompositeLight() };
  std::vector<Matte> Mattes;
  /// A mask in the pyramid's own layout (a label volume warped by the same camera), 0..1 (values
  /// beyond are clamped): the extinction is multiplied by it ("in") or by 1 - it ("out").
  const float* Mask = nullptr;
  bool MaskInside = true;
  double TerminationTransmittance = 1e-6;
  bool Preintegrated = false; ///< classify the segments between slices, not the slices
  /// A second variable in the pyramid's layout (a second volume warped by the same camera): when
  /// set, samples are classified by Table2 over the pair (first, second) instead of by Table
  /// (whose UnitDistance still applies).
  const float* Second = nullptr;
  TransferTable2 Table2;
  /// Gradient and Shaded: the gradients of the volume the pyramid was warped from (VolumeGradients
  /// of it, on SourceGrid, in frame mm like the pyramid's camera), interpolated trilinearly at each
  /// sample's point, instead of differences of the pyramid's slices. The slices are a depth step
  /// apart but a pixel apart across: their differences mix a secant along the ray with local
  /// derivatives across it, and where a sharp surface crosses a slice the normal swings (dark
  /// contour lines on opaque shaded surfaces).
  const float* SourceGradient = nullptr;
  GridGeometry SourceGrid;
};


/// The continuous coordinate of a value in a table of `entries` entries from `minimum`, `scale`
/// entries a unit: clamped to [0, entries - 1], and 0 for NaN (a sample with no value takes the
/// lowest entry, as the plain kernel's index does), so that it always names an entry.
inline double TableCoordinate(double value, double minimum, double scale, int entries)
{
  const double t = (value - minimum) * scale;
  const double last = entries - 1.0;
  return t > 0.0 ? (t < last ? t : last) : 0.0;
}

/// Shaded: what the lighting of a ray's samples shares, made once per ray: the unit vector towards
/// the viewer and, for each light, the unit vectors towards it and halfway to the viewer.
struct RayLighting
{
  Vec3 View = Vec3::Zero();
  std::vector<Vec3> Towards, Half; ///< one each per light of CompositeParams::Lights
};

/// The lighting of a ray of direction `direction` (frame mm); `out` keeps its vectors' capacity.
void PrepareLighting(const CompositeParams& params, const Vec3& direction, RayLighting& out);

/// Shaded: the light a sample with gradient g (frame mm) on a ray of direction `direction` receives,
/// ambient + for each light diffuse |N.L| + specular |N.H|^n (N = g / |g|, two-sided; the light at
/// the viewer along -direction); ambient + diffuse where g is zero (no surface).
double Lighting(const CompositeParams& params, const Vec3& g, const Vec3& direction);
/// The same light, with the ray's lighting prepared (PrepareLighting of its direction): the same
/// value to the last bit.
double Lighting(const CompositeParams& params, const Vec3& g, const RayLighting& ray);

/// "" when the parameters can be used, else what to fix (empty or unequal table arrays, a
/// non-finite or empty range, opacities outside 0..1, no light for Shaded, a bad matte).
std::string CheckComposite(const CompositeParams& params);

/// Components per pixel of a mode: 1 for Additive, 4 (premultiplied RGBA) otherwise.
int CompositeComponents(CompositeMode mode);

/// The gradient of the pyramid's data in frame mm (units per mm) at pyramid index (ii, jj, k), ii
/// and jj counted from the pyramid's corner (I0, J0); central differences, clamped at the ends.
/// (The gradient CompositeRows uses when no SourceGradient is given.)
Vec3 PyramidGradient(const float* samples, const PyramidGeometry& pyramid, int ii, int jj, int k);

/// The largest gradient magnitude (units per mm) over a sparse regular subsample of the pyramid:
/// the automatic GradientScale is half of it.
double LargestGradient(const float* samples, const PyramidGeometry& pyramid);

/// What compositing needs of the parameters whatever the rows: the extinction of each table
/// entry, its integrals for pre-integration, the packed table of the plain loop.
struct CompositeTables
{
  std::vector<double> Extinction, Cumulative, CumulativeColour, Extinction2;
  std::vector<float> Packed; ///< extinction, r, g, b per entry
};

/// The tables of `params` (checked by CheckComposite), made once per rendering.
CompositeTables PrepareComposite(const CompositeParams& params);

/// Render pyramid rows [rowBegin, rowEnd) (rows of the pyramid, 0 = pyramid.J0) into `image`, which
/// holds pyramid.Width() x pyramid.Height() pixels of CompositeComponents(mode) floats. Call
/// CheckComposite first; with Mode Gradient and GradientScale 0 pass LargestGradient's value.
/// Threads sharing one rendering share the `tables` of PrepareComposite(params).
void CompositeRows(const float* samples, const PyramidGeometry& pyramid,
                   const CompositeParams& params, const CompositeTables& tables,
                   double gradientScale, int rowBegin, int rowEnd, float* image);

/// The same, preparing the tables itself (for a single call).
void CompositeRows(const float* samples, const PyramidGeometry& pyramid,
                   const CompositeParams& params, double gradientScale, int rowBegin, int rowEnd,
                   float* image);

/// Pixels [begin, end) of a rendering as straight-alpha RGBA bytes, what a display blends over
/// what lies behind it: premultiplied RGBA (4 components) becomes colour C / A and alpha A; one
/// component (Additive) becomes white with alpha value * greyScale (1 / the largest value: the
/// line integral windowed to its range). `out` holds 4 bytes a pixel.
void StraightAlphaBytes(const float* rendering, int components, float greyScale,
                        std::size_t begin, std::size_t end, unsigned char* out);
} // namespace af
