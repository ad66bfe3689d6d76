/**
 * @file afPyramidGeometry.h
 * @brief Where a perspective viewing pyramid lies: the pixels, slices and depths of its camera,
 * and how it was antialiased. Shared by the warp (Perspective Pyramid), the compositing (Over
 * Projection), the fused ray path of "Over Composite" and the field-data codec that carries it
 * between them.
 *
 * Pyramid sample (i, j, k) lies on the ray of pixel (i, j) of P at depth z_k in front of the
 * source, k = 0 the farthest slice and k = N - 1 the nearest, the depths evenly spaced (see
 * afPerspectivePyramid.h for the method).
 */
#pragma once

#include "afDetectorCamera.h"

namespace af
{
/// Where a pyramid lies: pixels [I0, I1] x [J0, J1] of its camera P, N slices from far to near.
/// With PixelStep s, P's pixel (i, j) is the detector's (s i, s j).
struct PyramidGeometry
{
  Mat34 P = Mat34::Zero(); ///< normalised: unit last-row direction, the volume in front (z > 0)
  int PixelStep = 1;
  int Supersampling = 1;  ///< 2: each slice sampled at half-pixel steps, then the pixel tent
  double PixelTent = 0.0; ///< the tent's outer weight b of [b, 1 - 2b, b] (0 .. 1/4)
  int I0 = 0, I1 = -1, J0 = 0, J1 = -1;
  int Slices = 0;
  double FarDepth = 0.0, NearDepth = 0.0; ///< mm in front of the source
  double AntialiasingSigma = 0.0;         ///< mm; 0 when no low-pass was needed
  double FeatherSigma = 0.0;              ///< mm: the Feather's sigma
  /// The Gaussian the volume is blurred with before the warp, mm (antialiasing and feather).
  double BlurSigma() const;
  int Width() const { return I1 - I0 + 1; }
  int Height() const { return J1 - J0 + 1; }
  /// Depth of slice k, mm.
  double Depth(int k) const;
  /// Depth step between slices (positive), mm.
  double DepthStep() const;
  /// The frame (world) point of pyramid sample (i, j) on slice k, i and j detector pixels.
  Vec3 Point(double i, double j, int k) const;
};
} // namespace af
