/**
 * The inner loop of the common rendering: one variable classified by a packed table (extinction
 * and colour per entry, linear between entries), nothing weighing the samples, composited front
 * to back with the over operator. It is most of a re-render's time, so it has a vector kernel
 * (8 lanes, AVX2, chosen at run time) beside the scalar one; both compute the same single-precision
 * arithmetic, and a row's lanes never depend on each other.
 *
 * The Shaded mode of the fused path (afRayMarching.h) uses the same kernel with each sample's
 * light as a weight on its colour (CompositeLitRow).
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

/// CompositePlainRow with each sample's colour weighed by its light (light[i], the Shaded mode's
/// ambient, diffuse and specular sum): C += (w light) colour; the opacity and transmittance as
/// CompositePlainRow. Only the lanes VisibleLanes names read their light.
int CompositeLitRow(const float* row, int count, const PlainTable& table, float zeroBelow,
                    float zeroFrom, const float* exponent, const float* light, float termination,
                    const PlainState& state, bool vector = true);

/// Which of the first count (at most 32) samples of a row the row kernels composite, as a mask
/// (bit i for sample i): their ray lives (T[i] >= termination) and their table index lies
/// between the transparent ends.
unsigned VisibleLanes(const float* row, int count, const PlainTable& table, float zeroBelow,
                      float zeroFrom, const float* T, float termination, bool vector = true);

/// Whether this processor runs the vector kernel.
bool PlainVectorKernel();

} // namespace af
