/**
 * @file afPerspectivePyramid.h
 * @brief The truncated perspective viewing pyramid of an angiogram's projection: a volume
 * resampled so that compositing along one grid axis equals the angiogram's perspective view.
 *
 * Pyramid sample (i, j, k) lies on the ray of pixel (u, v) = (i, j) at depth z_k in front of the
 * X-ray source (MISSION.md's normalised P: x = P [X; 1] = z [u, v, 1]), with k = 0 the farthest
 * slice and k = N - 1 the nearest, the depths evenly spaced:
 *
 *   X(i, j, k) = M^-1 (z_k [i, j, 1]^T - p),   P = [M | p],   z_k = zFar - k (zFar - zNear) / (N -
 * 1).
 *
 * For a fixed k this is affine in (i, j): each slice is the volume resampled on the detector's
 * pixel grid scaled to its depth (scale z_k / f), one resampling from the source voxels. The
 * thesis (4.3.3, steps I-XII) scales the slices of a volume already turned to the view by
 * C_x = |I_screen - J_screen| / |I_frame - J_frame| about the piercing-point column: that is this
 * map when the volume's axes are the camera's (tested). Skew, unequal pixel aspect and mirrored
 * images are handled by M^-1 without a decomposition.
 *
 * The depth range and the pixel rectangle are the volume's own (its corners, cell convention, in
 * front of the source and inside the image): only what the image needs is modelled.
 *
 * Antialiasing, where a pixel's footprint F at the far depth (z / f mm) is coarse against the
 * voxels h. Supersampled (the default): once F passes 0.89 h, each slice is sampled at half-pixel
 * steps and filtered to the pixels with the pixel tent [b, 1 - 2b, b], b = min(1/4,
 * 2 (0.46^2 - (h / (sqrt 6 F))^2)); at b = 1/4 its double zero at 1 cycle/px leaves a point's
 * centroid unbiased by the pixel grid, nearer one voxel per pixel b shrinks so that the PSF stays
 * within 1.3 px FWHM. The half-pixel grid itself gets the Gaussian below once F/2 passes 0.58 h.
 * Gaussian: once F passes 0.58 h the volume is low-passed first by a Gaussian of sigma
 * sqrt((0.7 F)^2 - h^2 / 6), so that a sample's blur is 0.7 footprints (a voxel's centroid within
 * 0.04 px, a PSF of 1.6 px FWHM at one voxel per pixel). Neither low-passes along the rays: where
 * slices are farther apart than a voxel such a low-pass (it blurs the volume across the rays as
 * well) made every mode's image farther from the exact one. A Feather (FWHM, mm) blurs the volume on
 * purpose: a binary label mask warped this way becomes a matte with a Gaussian edge (thesis
 * Fig. 4.13).
 *
 * A PixelStep s > 1 samples every s-th pixel of each row and column: the pyramid is that of the
 * camera diag(1/s, 1/s, 1) P, whose pixel u' is the detector's u = s u'. Where the detector's
 * pixels are much finer than the voxels (a 512-pixel angiogram of a head CT at 1 mm: about 3 pixels
 * to a voxel), this models what the voxels support with s^2 times fewer samples; the rendering is
 * then interpolated back onto the detector's pixels (UpsampleImage). PixelStep 0 picks the
 * largest s whose footprint at the far depth needs no low-pass (0.58 of the smallest voxel).
 */
#pragma once

#include "afAffineResample.h"
#include "afPyramidGeometry.h"

#include <functional>
#include <string>
#include <vector>

namespace af
{
struct BrickMap;

/// How a pyramid whose pixels are coarse against the voxels is kept from aliasing.
enum class Antialias
{
  Off = 0,         ///< none
  Gaussian = 1,    ///< low-pass the volume to a blur of 0.7 footprints (centroids first)
  Supersampled = 2 ///< half-pixel samples and the pixel tent within a 1.3 px PSF (default)
};

struct PyramidParams
{
  int ImageSize[2] = { 0, 0 };     ///< detector width, height in pixels
  double SliceSpacing = 0.0;       ///< mm along the principal ray; 0: the volume's smallest spacing
  int MaximumSlices = 4096;        ///< more is an error (memory)
  double DepthRange[2] = { 0, 0 }; ///< near, far depth in mm; 0 0: the volume's own
  Kernel Interpolation = Kernel::Linear;
  Antialias Antialiasing = Antialias::Supersampled;
  double Feather = 0.0; ///< FWHM (mm) of a Gaussian the volume is blurred with first (masks)
  float Fill = 0.0f;    ///< value of samples outside the volume
  int PixelStep = 1;    ///< detector pixels per pyramid column and row; 0: automatic
  /// Where the volume ends: false (default), half a voxel beyond its outermost sample centres
  /// (each sample a cell); true, at those centres (VTK's image bounds, and ParaView's volume
  /// mappers). Samples beyond get Fill.
  bool EndAtOuterSamples = false;
};

/// Plan the pyramid of `volume` under P. "" or what to fix: a singular or non-finite P, a volume
/// reaching behind the source, a volume outside the image, too many slices, bad parameters.
std::string PlanPyramid(const GridGeometry& volume, const Mat34& P, const PyramidParams& params,
                        PyramidGeometry& pyramid);

/// The affine map from (i - I0, j - J0, 0, 1) of slice k to the continuous index of `volume`.
Mat4 SliceIndexMap(const GridGeometry& volume, const PyramidGeometry& pyramid, int k);

/// Fill the pyramid's samples (x = i fastest, then j, then k). `samples` holds the volume prepared
/// by PreparePyramidInput (low-passed and/or B-spline coefficients as the kernel needs). Slices
/// [kBegin, kEnd) are done; each depends only on its own index, so any split over threads gives
/// the same result. With the linear kernel, `bricks` (BuildBrickMap of `samples`, optional) lets
/// interior runs of a slice row be interpolated eight at a time from the bricks (AVX2): the same
/// values, with the taps of any slice orientation a few kilobytes apart.
void ResamplePyramidSlices(const float* samples, const GridGeometry& volume,
                           const PyramidGeometry& pyramid, const PyramidParams& params, int kBegin,
                           int kEnd, float* output, const BrickMap* bricks = nullptr);

/// The continuous volume index u of sample (i, j) of a slice under its SliceIndexMap, summed as
/// (t + i c0) + j c1: the order in which the warp and the ray march decide where a sample lies.
inline void SliceSampleIndex(const Mat4& map, int i, int j, double u[3])
{
  for (int a = 0; a < 3; ++a)
  {
    u[a] = (map(a, 3) + i * map(a, 0)) + j * map(a, 1);
  }
}

/// Whether the warp read the volume for a sample at continuous index x (else it wrote the fill):
/// within half a voxel of the outer sample centres (the cell convention), or, with
/// endAtOuterSamples, within them (up to the resamplers' tolerance of 1e-6 voxel).
bool SampleInsideVolume(const double x[3], const GridGeometry& volume, bool endAtOuterSamples);

/// The detector pixels a pyramid's pixels span, [u0, u1] x [v0, v1]: its own rectangle for
/// PixelStep 1, else (s I0 .. s I1) x (s J0 .. s J1); the last ray of a row or column may lie up
/// to s - 1 pixels beyond the image, and the extent then ends at the image's last pixel
/// (imageSize = detector width, height; 0 0: not clipped).
void DetectorExtent(const PyramidGeometry& pyramid, const int imageSize[2], int extent[4]);

/// Interpolate an image of `components` floats per pixel sampled on the pyramid's pixels (every
/// PixelStep-th detector pixel) onto the detector pixels of `extent` (DetectorExtent), bilinearly
/// (premultiplied colour and opacity interpolate as they composite). Rows [rowBegin, rowEnd) of
/// the detector extent are written, so threads may share the work.
void UpsampleImage(const float* coarse, const PyramidGeometry& pyramid, int components,
                   const int extent[4], int rowBegin, int rowEnd, float* fine);

/// Copy of the volume the resampling reads: blurred by the pyramid's BlurSigma(), then
/// turned into cubic B-spline coefficients for that kernel; empty when neither is needed (read
/// the voxels themselves). `parallel(count, work)` runs work(begin, end) over [0, count) (threads
/// and progress are the caller's).
std::vector<float> PreparePyramidInput(
  const float* voxels, const GridGeometry& volume, const PyramidGeometry& pyramid,
  const PyramidParams& params,
  const std::function<void(std::size_t, const std::function<void(std::size_t, std::size_t)>&)>&
    parallel);
} // namespace af
