/**
 * @file afPhantomAngiograms.h
 * @brief Simulated X-ray angiograms of the phantom: stereo pairs of PA and lateral views.
 *
 * Each view is a pinhole camera in frame millimetres (P = K [R | t], see afProjection.h) with the
 * piercing point at the detector centre and square pixels. A stereo pair turns the C-arm about the
 * frame's vertical axis (+z) through the isocentre by -StereoAngle/2 (left eye) and +StereoAngle/2
 * (right eye). A pixel's value is the exact line integral of attenuation from the source to the
 * detector, averaged over DetectorSubsamples x DetectorSubsamples rays spread over the pixel's
 * area.
 */
#pragma once

#include "afPhantomScene.h"
#include "afProjection.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace af
{
struct AngiographyParams
{
  std::array<int, 2> ImageDimensions{ 512, 512 }; ///< pixels: width (u), height (v)
  double PixelSpacing = 0.4;                      ///< mm at the detector (imager pixel spacing)
  double SourceToDetector = 1000.0;               ///< mm
  double SourceToIsocenter = 750.0;               ///< mm (source to patient)
  Vec3 Isocenter = Vec3::Zero();                  ///< frame mm, the C-arm's centre of rotation
  double StereoAngle = 7.0;                       ///< degrees between the two views of a pair
  int DetectorSubsamples = 3;                     ///< rays per pixel axis, 1..8
  double NoiseStandardDeviation = 0.0;            ///< added to the line integrals (dimensionless)
  std::uint64_t Seed = 1;
};

/// Empty when the parameters make sense for the scene, else a message that says what to fix.
std::string ValidateAngiography(const AngiographyParams& params, const PhantomScene& scene);

struct AngiogramView
{
  std::string Name;         ///< e.g. "PA_Left"
  std::string Direction;    ///< "PA" or "LAT"
  std::string Eye;          ///< "Left" or "Right"
  double GantryAngle = 0.0; ///< degrees about frame +z, applied to the base view
  int Width = 0, Height = 0;
  double PixelSpacing = 0.0, SourceToDetector = 0.0, SourceToIsocenter = 0.0;
  Mat3 K = Mat3::Identity();
  Mat3 R = Mat3::Identity();
  Vec3 Source = Vec3::Zero(); ///< frame mm
  Mat34 P = Mat34::Zero();    ///< normalised
};

/// PA_Left, PA_Right, LAT_Left, LAT_Right. PA: source posterior, detector anterior; LAT: source at
/// the patient's right, detector at the left. Rows run from superior to inferior in both.
std::vector<AngiogramView> MakeStereoViews(const AngiographyParams& params);

/// Render rows [rowBegin, rowEnd) of a view into full images (index u + width * v). Any output
/// pointer may be null. Thread-safe for disjoint row ranges.
void RenderAngiogramRows(const PhantomScene& scene, const AngiogramView& view,
                         const AngiographyParams& params, int viewIndex, int rowBegin, int rowEnd,
                         float* unsubtracted, float* subtracted, float* markers);
} // namespace af
