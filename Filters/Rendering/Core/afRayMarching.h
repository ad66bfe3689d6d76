/**
 * @file afRayMarching.h
 * @brief The fused path of a new view: each ray of a perspective pyramid marched through the
 * volume itself, its samples interpolated, classified and composited with the "over" operator as
 * they are reached, front to back, without a materialised pyramid.
 *
 * The rays, depths and samples are the pyramid's own (afPerspectivePyramid.h): sample k of pixel
 * (i, j) is read at the continuous index SliceIndexMap(k) (i, j, 0, 1) with the linear kernel,
 * exactly as ResamplePyramidSlices computes it, and composited with the arithmetic of the plain
 * kernel (afPlainCompositing.h) or of the Additive mode (afOverCompositing.h). So the image equals
 * Over Projection of Perspective Pyramid on the same settings (tested to 1e-6), while a new view
 * costs only the samples that can change the image:
 * - a ray starts and ends where it enters and leaves the volume (when the outside fill is
 *   transparent under the transfer function);
 * - a ray stops once its transmittance falls below the termination threshold;
 * - a ray crosses bricks of 8 x 8 x 8 voxels whose value range the transfer function maps to zero
 *   extinction in one step (the brick map holds each brick's minimum and maximum, rebuilt only
 *   when the volume changes; which bricks are empty is decided per transfer function). Skipped
 *   samples are exactly those that would add nothing, so skipping does not change the image.
 *
 * Every pixel depends only on its own ray: any split of the rows over threads gives the same image.
 *
 * Shaded takes the volume's own gradients (CompositeParams::SourceGradient, as Over Projection's
 * SourceVolume gives them) and the general compositing's arithmetic, sample by sample.
 *
 * @warning Only what the materialised path computes per sample can be fused: the linear kernel,
 * no antialiasing low-pass or supersampled slices, no feather; one variable classified by its
 * table (Colour Opacity, Opacity Only, Shaded with the volume's gradients) or Additive; no mattes,
 * masks, pre-integration, nor the Gradient mode (its scale is the pyramid's largest gradient).
 * CheckMarch says which of these a setting needs, and the caller then warps the pyramid instead.
 */
#pragma once

#include "afBrickMap.h"
#include "afKeptSamples.h"
#include "afOverCompositing.h"
#include "afPlainCompositing.h"
#include "afShadedLanes.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace af
{
/// "" when a pyramid of these settings can be marched (the fused path gives its image), else the
/// setting that needs the materialised pyramid.
std::string CheckMarch(const PyramidGeometry& pyramid, const PyramidParams& pyramidParams,
                       const CompositeParams& composite);

/// One rendering by ray marching: what every row shares (the slices' index maps, the rays' table,
/// which bricks are empty), made once; Rows() may then run on many threads.
class RayMarch
{
public:
  /// `voxels` and `bricks` are the volume's (BuildBrickMap of it); `tables` PrepareComposite's of
  /// `composite`. All must outlive this object. Call CheckMarch and CheckComposite first.
  RayMarch(const float* voxels, const GridGeometry& volume, const BrickMap& bricks,
           const PyramidGeometry& pyramid, const PyramidParams& pyramidParams,
           const CompositeParams& composite, const CompositeTables& tables);

  /// Render pyramid rows [rowBegin, rowEnd) into `image` (pyramid.Width() x pyramid.Height()
  /// pixels of CompositeComponents(mode) floats, as CompositeRows writes it). Returns the number of
  /// samples interpolated, for benchmarks.
  std::size_t Rows(int rowBegin, int rowEnd, float* image) const;

  /// Interpolate interior samples with the AVX2 kernel where the processor has it (the default),
  /// or with the scalar one; both give the same values (tested).
  void UseVectorKernel(bool on);

  /// March only slices [first, last] (a depth segment, afDepthSegments.h; all slices by
  /// default): the image is then that segment's alone, for CompositeSegments to join with the
  /// others'.
  void MarchSlices(int first, int last);

  /// The share of bricks the transfer function leaves empty (0..1).
  double EmptyBrickShare() const;

  /// Keep every sample this march interpolates in `keep` (cleared first), for a later march of
  /// the same pyramid, volume and fill with another transfer function. Not for Additive.
  void KeepSamples(KeptSamples& keep);
  /// Read the samples `kept` holds instead of interpolating them again, where they serve: the
  /// pyramid, volume, fill and volume edges must be the kept march's (the caller's test). False
  /// (and nothing read) when this transfer function needs bricks the kept march passed over as
  /// empty; slices or rays the kept march did not sample are then interpolated as usual.
  bool ReadKeptSamples(const KeptSamples& kept);

private:
  /// The value of pixel (i, j)'s sample on slice k (continuous index x), as ResamplePyramidSlices
  /// computes it.
  float Sample(int i, int j, int k, const double x[3]) const;
  /// The brick of an interior sample with index floors f, and whether it is empty.
  std::size_t BrickIndex(const int f[3]) const;
  bool EmptyBrick(const int f[3]) const;
  /// Whether the resampler writes the fill for a sample at continuous index x (clearly outside).
  bool Outside(const double x[3]) const;
  /// Whether every brick that interior indices in [low, high] fall in is empty.
  bool EmptyBricks(const double low[3], const double high[3]) const;
  /// Linear interpolation of an interior sample (index x, its floors f).
  float Interpolate(const int f[3], const double x[3]) const;
  /// The samples of a tile's live rays on slice k into `values`: where the whole tile's taps lie
  /// inside the volume, and elsewhere (the fill, the border shell, EndAtOuterSamples).
  void InteriorSamples(int i0, int i1, int j0, int j1, int k, const float* T, float termination,
                       float* values, std::size_t& samples) const;
  void BorderSamples(int i0, int i1, int j0, int j1, int k, const float* T, float termination,
                     float* values, std::size_t& samples) const;
  /// What a thread's tiles reuse: for Shaded each ray's constants.
  struct Scratch
  {
    std::vector<Vec3> Direction;          ///< per unit depth, frame mm
    /// The index step from a sample to its segment's front end, planar (axis a of ray r at
    /// a Direction.size() + r).
    std::vector<double> Front;
    std::vector<RayLighting> Lighting;
    /// The rays' light vectors in single precision, as ShadedLanes::Lit reads them (stride: the
    /// tile's rays).
    std::vector<float> Lit;
    /// Where this Rows() call keeps its tiles' samples (KeepSamples; null when it keeps none), and
    /// its index.
    KeptSamples::Arena* Arena = nullptr;
    std::size_t ArenaIndex = 0;
  };
  /// One ray of the Additive mode (every slice counts).
  void Ray(int i, int j, float* out, std::size_t& samples) const;
  /// Pixels [i0, i1) x [j0, j1) (at most TileWidth x TileHeight) marched together, slice by slice,
  /// with the plain kernel: a slice is skipped for the whole tile where its samples all lie outside
  /// the volume (the fill transparent) or in empty bricks, and the tile stops once every ray has.
  template <bool Shaded>
  void Tile(int i0, int i1, int j0, int j1, Scratch& scratch, float* image,
            std::size_t& samples) const;
  /// Shaded: composite a tile's samples on slice k (`values`) with the plain kernel, each
  /// sample's colour weighed by its light (CompositeLitRow), into the tile's accumulators
  /// (`tile`, rows of i1 - i0); `exponent` per ray as the plain kernel reads it, the rays'
  /// constants in `rays`. Returns how many rays terminated.
  /// The light of a slice's samples: `Out` (one a ray of the tile) gets it where a sample is lit,
  /// `Lit` says which; `Kept` and `KeptLit` (or null) what a kept march lit there already.
  struct SliceLight
  {
    float* Out = nullptr;
    std::uint64_t Lit[2] = { 0, 0 };
    const float* Kept = nullptr;
    const std::uint64_t* KeptLit = nullptr;
  };
  int ShadeSlice(int i0, int i1, int j0, int j1, int k, const float* values, const float* exponent,
                 const Scratch& rays, const PlainState& tile, float termination,
                 SliceLight& light) const;
  static constexpr int TileWidth = 16, TileHeight = 8;
  /// The slot of the tile whose first pixel is (i0, j0) in KeptSamples::Tiles.
  std::size_t TileSlot(int i0, int j0) const;
  KeptSamples* Keep = nullptr;       ///< where this march keeps its samples
  const KeptSamples* Kept = nullptr; ///< the samples this march reads
  bool KeptLight = false;            ///< and their light (Shaded, the same lighting)
  /// Shaded: what the light of a sample depends on besides its gradients and its ray.
  std::vector<double> LightingKey() const;

  const float* Voxels;
  GridGeometry Volume;
  const BrickMap& Bricks;
  PyramidGeometry Pyramid;
  PyramidParams Params;
  const CompositeParams& Composite;
  const CompositeTables& Tables;
  std::optional<VolumeGradientField> Gradients; ///< Shaded: the volume's own gradients
  Mat3 GradientFromIndex;                       ///< A^T, A the volume's index-from-physical map
  ShadedLighting LanesLighting; ///< Shaded: GradientFromIndex and the lights in single precision
  bool LanesVector = false;     ///< Shaded: eight samples' light at once by the AVX2 kernel
  Vec3 Source; ///< the X-ray source (frame mm)
  /// The gradient (frame mm) at continuous index x, depth z along the ray of `direction`: from the
  /// bricked gradients where x is interior and they are there, else the field's own interpolation
  /// at the point.
  Vec3 GradientAt(const double x[3], double z, const Vec3& direction) const;
  std::vector<Mat4> Maps; ///< SliceIndexMap of each slice
  int FirstSlice = 0, LastSlice = -1; ///< the slices marched (MarchSlices), nearest last
  Mat3 Minv;
  // The plain kernel's table and where its extinction is zero.
  PlainTable Table;
  const float* Packed = nullptr;
  int Entries = 0;
  float Lowest = 0.0f, ToIndex = 0.0f, ZeroBelow = 0.0f, ZeroFrom = 0.0f;
  bool FillVisible = true; ///< samples outside the volume (the fill) add to the image
  bool Vector = false; ///< interior samples by the AVX2 kernel (bit-identical to the scalar one)
  std::vector<unsigned char> Empty; ///< per brick: the transfer function maps its range to zero
};
} // namespace af
