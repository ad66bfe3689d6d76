// The plain compositing kernel (one variable, colour or opacity): its exp, the vector kernel
// against the scalar one on long rays with transparent ends, NaN samples and terminating rays,
// both against double precision, and the exactness of the transparent-end skip; the lit rows of
// the fused path's Shaded mode against a double-precision oracle.
#include "PyramidScenes.h"
#include "afOverCompositing.h"
#include "afPlainCompositing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace aftest;

namespace
{
/// Composites `slices` rows of `width` samples with the plain kernel (vector or scalar; lit by
/// `light`, one per sample, when it is given) and returns T, R, G, B, A one after the other.
std::vector<float> PlainComposite(const std::vector<float>& rows, int width, int slices,
                                  const af::PlainTable& table, const std::vector<float>& exponent,
                                  float termination, bool vector, int& terminated,
                                  const std::vector<float>* light = nullptr)
{
  std::vector<float> state(5 * static_cast<std::size_t>(width), 0.0f);
  std::fill(state.begin(), state.begin() + width, 1.0f);
  af::PlainState s;
  s.T = state.data();
  s.R = s.T + width;
  s.G = s.R + width;
  s.B = s.G + width;
  s.A = s.B + width;
  float below = 0.0f, from = 0.0f;
  af::TransparentEnds(table, below, from);
  terminated = 0;
  for (int k = 0; k < slices; ++k)
  {
    const std::size_t at = static_cast<std::size_t>(k) * width;
    terminated += light
      ? af::CompositeLitRow(rows.data() + at, width, table, below, from, exponent.data(),
                            light->data() + at, termination, s, vector)
      : af::CompositePlainRow(rows.data() + at, width, table, below, from, exponent.data(),
                              termination, s, vector);
  }
  return state;
}
} // namespace

TEST(OverCompositing, PlainKernelNegativeExpIsSinglePrecisionExact)
{
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i)
  {
    const double x = -87.0 * i / 200000.0;
    const double exact = std::exp(static_cast<double>(static_cast<float>(x)));
    worst = std::max(worst, std::abs(af::NegativeExp(static_cast<float>(x)) - exact) / exact);
  }
  EXPECT_LT(worst, 2e-7);
  EXPECT_EQ(af::NegativeExp(0.0f), 1.0f);
  EXPECT_GT(af::NegativeExp(-1e4f), 0.0f); // clamped, not zero or denormal garbage
  EXPECT_LT(af::NegativeExp(-1e4f), 1e-37f);
}

TEST(OverCompositing, PlainKernelVectorAndScalarAgreeOnLongRays)
{
  // 37 pixels (four vector blocks and a scalar tail), 600 slices, samples beyond both table
  // ends (transparent ends: the first and last 10 entries have no opacity), NaN samples, and a
  // termination threshold some rays reach.
  const int width = 37, slices = 600, entries = 256;
  af::TransferTable t = RandomTable(entries, -100.0, 400.0, 11, 0.05);
  for (int e = 0; e < 10; ++e)
  {
    t.Opacity[e] = t.Opacity[entries - 1 - e] = 0.0f;
  }
  t.Opacity[128] = 0.9f; // a few rays terminate
  af::CompositeParams p;
  p.Table = t;
  const af::CompositeTables tables = af::PrepareComposite(p);
  af::PlainTable table;
  table.Packed = tables.Packed.data();
  table.Entries = entries;
  table.Lowest = -100.0f;
  table.ToIndex = static_cast<float>((entries - 1) / 500.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-200.0f, 500.0f);
  std::vector<float> rows(static_cast<std::size_t>(width) * slices);
  for (float& v : rows)
  {
    v = u(rng);
  }
  rows[5] = rows[3 * width + 17] = std::nanf("");
  std::vector<float> exponent(width);
  for (int i = 0; i < width; ++i)
  {
    exponent[i] = 0.5f + 0.01f * i;
  }
  const float termination = 1e-4f;
  int tv = 0, ts = 0;
  const std::vector<float> vec =
    PlainComposite(rows, width, slices, table, exponent, termination, true, tv);
  const std::vector<float> sca =
    PlainComposite(rows, width, slices, table, exponent, termination, false, ts);
  EXPECT_EQ(tv, ts);
  EXPECT_GT(ts, 0);
  EXPECT_LT(ts, width);
  double differ = 0.0;
  for (std::size_t i = 0; i < vec.size(); ++i)
  {
    differ = std::max(differ, static_cast<double>(std::abs(vec[i] - sca[i])));
  }
  EXPECT_EQ(differ, 0.0) << "vector kernel " << (af::PlainVectorKernel() ? "on" : "off");
  int below = 0;
  for (int i = 0; i < width; ++i)
  {
    below += sca[i] < termination ? 1 : 0;
  }
  EXPECT_EQ(below, ts);

  // Against double precision without early termination: 600 slices of single-precision sums.
  int unused = 0;
  const std::vector<float> all =
    PlainComposite(rows, width, slices, table, exponent, 0.0f, true, unused);
  double worst = 0.0;
  for (int i = 0; i < width; ++i)
  {
    double T = 1.0, C[3] = { 0, 0, 0 }, A = 0.0;
    for (int k = 0; k < slices; ++k)
    {
      double v = rows[static_cast<std::size_t>(k) * width + i];
      v = std::isnan(v) ? -100.0 : v;
      const double x = std::clamp((v + 100.0) * (entries - 1) / 500.0, 0.0, entries - 1.0);
      const int e = std::min(static_cast<int>(x), entries - 2);
      const double f = x - e;
      const double tau = (1 - f) * tables.Extinction[e] + f * tables.Extinction[e + 1];
      const double a = 1.0 - std::exp(-tau * exponent[i]);
      for (int c = 0; c < 3; ++c)
      {
        C[c] += T * a * ((1 - f) * t.Colour[3 * e + c] + f * t.Colour[3 * e + 3 + c]);
      }
      A += T * a;
      T *= 1.0 - a;
    }
    worst = std::max({ worst, std::abs(all[i] - T), std::abs(all[width + i] - C[0]),
                       std::abs(all[2 * width + i] - C[1]), std::abs(all[3 * width + i] - C[2]),
                       std::abs(all[4 * width + i] - A) });
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(OverCompositing, PlainKernelSkipsExactlyTheTransparentEnds)
{
  // Entries 0-4 and 12-15 transparent (a one-entry gap inside counts as visible territory).
  const int entries = 16;
  std::vector<float> packed(4 * entries, 0.5f);
  for (int e = 0; e < entries; ++e)
  {
    packed[4 * e] = (e >= 5 && e <= 11 && e != 8) ? 0.3f : 0.0f;
  }
  af::PlainTable table;
  table.Packed = packed.data();
  table.Entries = entries;
  float below = 0.0f, from = 0.0f;
  af::TransparentEnds(table, below, from);
  EXPECT_EQ(below, 4.0f);
  EXPECT_EQ(from, 12.0f);
  for (int i = 0; i <= 1500; ++i)
  {
    const float t = i / 100.0f;
    const int e = std::min(static_cast<int>(t), entries - 2);
    const float f = t - e;
    const float tau = packed[4 * e] + f * (packed[4 * e + 4] - packed[4 * e]);
    if (t <= below || t >= from)
    {
      EXPECT_EQ(tau, 0.0f) << "t = " << t;
    }
    else if (e != 7 && e != 8)
    {
      EXPECT_GT(tau, 0.0f) << "t = " << t;
    }
  }
  // The last entry visible: nothing is transparent at the top.
  packed[4 * (entries - 1)] = 0.1f;
  af::TransparentEnds(table, below, from);
  EXPECT_TRUE(std::isinf(from));
  // Nothing visible: everything is skipped.
  std::fill(packed.begin(), packed.end(), 0.0f);
  af::TransparentEnds(table, below, from);
  EXPECT_TRUE(below >= 15.0f && from <= 0.0f);
}

TEST(OverCompositing, LitRowsCompositeAsADoublePrecisionOracleWithBothKernels)
{
  // The fused path's Shaded mode: the plain kernel with each sample's colour weighed by its
  // light (CompositeLitRow). 21 pixels (two vector blocks and a scalar tail), 400 slices, NaN
  // samples, values beyond the table, a transparent gap and rays that terminate: the AVX2 kernel
  // gives the scalar one's bits, VisibleLanes names every sample that changes a pixel, and
  // both follow the formula written out in double precision; light 1 is the plain kernel.
  const int width = 21, slices = 400, entries = 64;
  af::TransferTable t = RandomTable(entries, -100.0, 1100.0, 9, 0.08);
  for (int e = 0; e < entries; ++e)
  {
    if (e < 10 || (e > 30 && e < 36))
    {
      t.Opacity[e] = 0.0f;
    }
  }
  af::CompositeParams p;
  p.Table = t;
  const af::CompositeTables tables = af::PrepareComposite(p);
  af::PlainTable table;
  table.Packed = tables.Packed.data();
  table.Entries = entries;
  table.Lowest = -100.0f;
  table.ToIndex = static_cast<float>((entries - 1) / 1200.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(width) * slices;
  std::vector<float> rows(n), light(n), ones(n, 1.0f);
  for (std::size_t i = 0; i < n; ++i)
  {
    rows[i] = i % 37 == 3 ? std::nanf("") : static_cast<float>(-300.0 + 1700.0 * unit(rng));
    light[i] = static_cast<float>(0.2 + unit(rng));
  }
  std::vector<float> exponent(width);
  for (int i = 0; i < width; ++i)
  {
    exponent[i] = i < 2 ? 0.004f : static_cast<float>(0.4 + unit(rng)); // pixels 0, 1 stay live
  }
  const float termination = 1e-3f;
  int tv = 0, ts = 0, tp = 0, to = 0;
  const std::vector<float> vec =
    PlainComposite(rows, width, slices, table, exponent, termination, true, tv, &light);
  const std::vector<float> sca =
    PlainComposite(rows, width, slices, table, exponent, termination, false, ts, &light);
  EXPECT_EQ(tv, ts);
  EXPECT_GT(ts, 2);
  EXPECT_LT(ts, width - 1); // some rays stay live to the end
  for (std::size_t i = 0; i < vec.size(); ++i)
  {
    ASSERT_EQ(vec[i], sca[i]) << "state " << i;
  }
  const std::vector<float> unlit =
    PlainComposite(rows, width, slices, table, exponent, termination, true, tp, &ones);
  const std::vector<float> plain =
    PlainComposite(rows, width, slices, table, exponent, termination, true, to);
  EXPECT_EQ(unlit, plain);

  // VisibleLanes, row by row, against the lanes whose transmittance or opacity the kernel moves.
  std::vector<float> state(5 * static_cast<std::size_t>(width), 0.0f);
  std::fill(state.begin(), state.begin() + width, 1.0f);
  af::PlainState s{ state.data(), state.data() + width, state.data() + 2 * width,
                    state.data() + 3 * width, state.data() + 4 * width };
  float below = 0.0f, from = 0.0f;
  af::TransparentEnds(table, below, from);
  int named = 0, changed = 0;
  for (int k = 0; k < slices; ++k)
  {
    const float* row = rows.data() + static_cast<std::size_t>(k) * width;
    unsigned visible[2] = { 0, 0 };
    for (int b = 0; b < 2; ++b)
    {
      const int lanes = std::min(8, width - 8 * b);
      visible[b] =
        af::VisibleLanes(row + 8 * b, lanes, table, below, from, s.T + 8 * b, termination, true);
      EXPECT_EQ(
        visible[b],
        af::VisibleLanes(row + 8 * b, lanes, table, below, from, s.T + 8 * b, termination, false));
    }
    const std::vector<float> before = state;
    af::CompositeLitRow(row, width, table, below, from, exponent.data(),
                        light.data() + static_cast<std::size_t>(k) * width, termination, s);
    for (int i = 0; i < 16; ++i)
    {
      const bool on = (visible[i / 8] >> (i % 8) & 1u) != 0;
      const bool moved = state[4 * width + i] != before[4 * width + i] || state[i] != before[i];
      // A visible sample may round to no change (a tiny extinction); an invisible one never moves.
      EXPECT_TRUE(on || !moved) << "slice " << k << " pixel " << i;
      named += on ? 1 : 0;
      changed += on && moved ? 1 : 0;
    }
  }
  EXPECT_GT(named, 100);
  EXPECT_GT(changed, named / 2);

  // Against double precision, with the same termination (no pixel near the threshold decides
  // differently at this table: the terminations agree).
  double worst = 0.0;
  int terminated = 0;
  for (int i = 0; i < width; ++i)
  {
    double T = 1.0, C[3] = { 0, 0, 0 }, A = 0.0;
    for (int k = 0; k < slices && T >= termination; ++k)
    {
      const std::size_t at = static_cast<std::size_t>(k) * width + i;
      const double v = std::isnan(rows[at]) ? -100.0 : rows[at];
      const double x = std::clamp((v + 100.0) * (entries - 1) / 1200.0, 0.0, entries - 1.0);
      const int e = std::min(static_cast<int>(x), entries - 2);
      const double f = x - e;
      const double tau = (1 - f) * tables.Extinction[e] + f * tables.Extinction[e + 1];
      if (!(tau > 0.0))
      {
        continue;
      }
      const double a = 1.0 - std::exp(-tau * exponent[i]);
      for (int c = 0; c < 3; ++c)
      {
        C[c] += T * a * light[at] * ((1 - f) * t.Colour[3 * e + c] + f * t.Colour[3 * e + 3 + c]);
      }
      A += T * a;
      T *= 1.0 - a;
    }
    terminated += T < termination ? 1 : 0;
    worst = std::max({ worst, std::abs(sca[i] - T), std::abs(sca[width + i] - C[0]),
                       std::abs(sca[2 * width + i] - C[1]), std::abs(sca[3 * width + i] - C[2]),
                       std::abs(sca[4 * width + i] - A) });
  }
  EXPECT_EQ(terminated, ts);
  EXPECT_LT(worst, 1e-5);
}
