/**
 * @file afShadedLanes.h
 * @brief The Shaded mode's light for up to eight samples of neighbouring rays at once, in single
 * precision from the bricked gradients (BrickMap::Gradients), for the fused path
 * (afRayMarching.h).
 *
 * Per sample, as Lighting (afOverCompositing.h) and the general compositing compute it: the
 * gradients at the sample and at its segment's front end, trilinear from the stored gradients and
 * turned into frame mm; the stronger of the two; then ambient + for each light diffuse |N.L| +
 * specular |N.H|^n. In single precision the light differs from the double-precision one by a few
 * parts in 10^7. Only the choice of the stronger gradient could differ by more, where the two are
 * nearly equal: such lanes are flagged (Tie) for the caller to decide in double precision, as the
 * materialised path does.
 *
 * The AVX2 kernel and the scalar one give the same light to the last bit (the same operations in
 * the same order, no fused multiply-add), so an image does not depend on the processor.
 */
#pragma once

#include "afBrickMap.h"

#include <cstddef>
#include <vector>

namespace af
{
/// What every sample of one rendering shares.
struct ShadedLighting
{
  float Matrix[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }; ///< frame mm gradient from index gradient, rows
  float Ambient = 0.25f, Diffuse = 0.75f, Specular = 0.0f;
  double SpecularPower = 20.0;
  std::vector<float> Intensity; ///< per light
  /// The volume's dimensions less one: a point reads the bricked gradients where every index lies
  /// in [0, Limit).
  double Limit[3] = { 0, 0, 0 };
};

/// Up to eight samples of neighbouring rays on one slice row, and their light.
struct ShadedLanes
{
  static constexpr int Width = 8;
  int Lanes = Width; ///< lanes in use, the first ones
  /// Lane q's sample lies at continuous index Row + (Pixel + q) Step, its segment's front end
  /// Front further (axis a of lane q at Front[a Stride + q]).
  double Row[3] = { 0, 0, 0 }, Step[3] = { 0, 0, 0 };
  int Pixel = 0;
  const double* Front = nullptr;
  bool Shade[Width]; ///< the lanes to light
  /// The rays' unit vectors towards each light (L) and halfway to the viewer (H), planar: component
  /// c of light l's L for lane q at Lit[(6 l + c) Stride + q], its H at Lit[(6 l + 3 + c) Stride + q].
  const float* Lit = nullptr;
  std::size_t Stride = 0;
  /// Out, for each lane to light: its sample's and front end's continuous indices; whether both
  /// lie inside the bricked gradients (Fast); and for those the light, and whether the two
  /// gradients' strengths (squared norms) agree within 1e-4 (relative), where double precision
  /// may choose the other one (Tie). The caller lights the others in double.
  double Point[Width][2][3];
  bool Fast[Width];
  float Light[Width];
  bool Tie[Width];
  /// Out: the lanes to light in double (bit q: Shade[q] and not Fast[q] or Tie[q]).
  unsigned Double = 0;
};

/// Whether the AVX2 kernel may be used on these bricks (the processor has AVX2; the gradients'
/// offsets fit 32 bits).
bool ShadedLanesVector(const BrickMap& bricks);

/// Each lane's points, and the light of the Fast ones: the stronger of the gradients (frame mm) at
/// its sample and at its front end, trilinear from the bricked gradients (BrickMap::Gradients;
/// where the bricks hold none, no lane is Fast); then ambient + for each light diffuse |N.L| +
/// specular |N.H|^n. By AVX2
/// when `vector` (ShadedLanesVector) and all eight lanes are in use, else scalar: the same points,
/// lanes and light to the last bit.
void ShadeLanes(const BrickMap& bricks, const ShadedLighting& lighting, ShadedLanes& lanes,
                bool vector);
} // namespace af
