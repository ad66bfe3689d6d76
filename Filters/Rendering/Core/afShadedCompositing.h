/**
 * @file afShadedCompositing.h
 * @brief The Shaded mode's classification and over-compositing of up to eight neighbouring rays'
 * samples on one slice row, for the fused path (afRayMarching.h), in double precision as the
 * general compositing (afCompositeRows.cxx) computes them:
 *
 *   t = clamp((s - minimum) scale, 0, entries - 1), e = min(floor t, entries - 2), f = t - e,
 *   tau = (1 - f) x[e] + f x[e + 1] (x the table's extinction per unit distance),
 *   a = 1 - NegativeExp(float(-tau ds)), w = T a,
 *   C += w light colour(e, f), A += w, T *= 1 - a.
 *
 * The AVX2 kernel (eight lanes as two of four doubles) and the scalar one do the same operations
 * in the same order, without fused multiply-add, so they give the same bits.
 */
#pragma once

namespace af
{
/// The table as the Shaded lanes read it.
struct ShadedTable
{
  const double* Extinction = nullptr; ///< per entry, per unit distance
  const float* Colour = nullptr;      ///< r, g, b per entry
  int Entries = 0;
  double Minimum = 0.0; ///< the scalar of entry 0
  double Scale = 0.0;   ///< entries per scalar unit
};

/// Up to eight lanes' classification: the entry, the fraction and the extinction of each, and
/// which lanes add to their pixel (a live ray, live[q] > 0, and tau > 0).
struct ShadedClasses
{
  static constexpr int Width = 8;
  int Entry[Width];
  double Fraction[Width], Tau[Width];
  bool Shade[Width];
};

/// Classifies lanes 0 .. lanes - 1 of `values`; returns whether any lane adds. By AVX2 when
/// `vector` and all eight lanes are in use.
bool ClassifyShaded(const ShadedTable& table, const float* values, const float* live, int lanes,
                    ShadedClasses& classes, bool vector);

/// The lanes' accumulators (transmittance, premultiplied colour planes, opacity; lane q at index
/// q of each) and their rays: segment length in unit distances, and `live`, set to 0 where the
/// transmittance falls below `termination`.
struct ShadedPixels
{
  double* T = nullptr;
  double* C[3] = { nullptr, nullptr, nullptr };
  double* A = nullptr;
  float* Live = nullptr;
  const double* Segment = nullptr;
};

/// Composites the lanes that add, each with its light; returns how many rays terminated. By AVX2
/// when `vector` and all eight lanes are in use.
int CompositeShaded(const ShadedTable& table, const ShadedClasses& classes, const double light[8],
                    int lanes, const ShadedPixels& pixels, double termination, bool vector);
} // namespace af
