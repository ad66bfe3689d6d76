/**
 * The inner loop of the common rendering: one variable classified by a packed table (extinction
 * and colour per entry, linear between entries), nothing weighing the samples, composited front
 * to back with the over operator. It is most of a re-render's time, so it has a vector kernel
 * (8 lanes, AVX2, chosen at run time) beside the scalar one; both compute the same single-precision
 * arithmetic, and a row's lanes never depend on each other.
 *
 * Rows whose samples all classify as empty (the table's transparent ends) or whose rays have all
 * terminated are skipped eight pixels at a time without a table look-up.
 */
#pragma once

#include "afNegativeExp.h" // NegativeExp, the kernels' exponential

namespace af
{
/// The packed table of PrepareComposite and how a scalar finds its entry.
struct PlainTable
{
  const float* Packed = nullptr; ///< extinction per unit distance, r, g, b per entry
  int Entries = 0;
  float Lowest = 0.0f;  ///< the scalar of entry 0
  float ToIndex = 0.0f; ///< entries per scalar unit
  bool Colour = true;   ///< false: opacity only (no colour look-ups)
};

/// Per-pixel accumulators of a row: transmittance, premultiplied colour and opacity.
struct PlainState
{
  float* T = nullptr;
  float* R = nullptr;
  float* G = nullptr;
  float* B = nullptr;
  float* A = nullptr;
};

/// Where a table's extinction is zero: table indices t <= zeroBelow or t >= zeroFrom classify as
/// exactly transparent.
void TransparentEnds(const PlainTable& table, float& zeroBelow, float& zeroFrom);

/// Composites one slice's row (count samples) behind state. exponent[i] is pixel i's segment
/// length over the table's unit distance; pixels with T < termination are left as they are.
/// Returns how many pixels fell below termination on this row. vector = false forces the scalar
/// kernel (for tests).
int CompositePlainRow(const float* row, int count, const PlainTable& table, float zeroBelow,
                      float zeroFrom, const float* exponent, float termination,
                      const PlainState& state, bool vector = true);

/// Whether this processor runs the vector kernel.
bool PlainVectorKernel();

} // namespace af
