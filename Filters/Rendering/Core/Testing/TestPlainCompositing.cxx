// The plain compositing kernel (one variable, colour or opacity): its exp, the vector kernel
// against the scalar one on long rays with transparent ends, NaN samples and terminating rays,
// both against double precision, and the exactness of the transparent-end skip; the fused
// path's Shaded lanes against a double-precision oracle.
#include "PyramidScenes.h"
#include "afOverCompositing.h"
#include "afPlainCompositing.h"
#include "afShadedCompositing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace aftest;

namespace
{
/// Composites `slices` rows of `width` samples with the plain kernel (vector or scalar) and
/// returns T, R, G, B, A one after the other.
std::vector<float> PlainComposite(const std::vector<float>& rows, int width, int slices,
                                  const af::PlainTable& table, const std::vector<float>& exponent,
                                  float termination, bool vector, int& terminated)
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
    terminated +=
      af::CompositePlainRow(rows.data() + static_cast<std::size_t>(k) * width, width, table, below,
                            from, exponent.data(), termination, s, vector);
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

TEST(OverCompositing, ShadedLanesCompositeAsADoublePrecisionOracleWithBothKernels)
{
  // The fused path's Shaded classification and compositing (afShadedCompositing.h), eight lanes
  // of long rays with NaN samples, dead lanes, values beyond the table, a transparent gap and
  // rays that terminate: the AVX2 kernel gives the scalar one's bits, and both follow the
  // formula written out here in double precision (the exponential in double: within 1e-6).
  constexpr int W = af::ShadedClasses::Width, N = 300;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int entries = 64;
  std::vector<double> extinction(entries);
  std::vector<float> colour(3 * entries);
  for (int e = 0; e < entries; ++e)
  {
    extinction[e] = e < 10 || (e > 30 && e < 36) ? 0.0 : 0.02 + 0.3 * unit(rng);
    for (int c = 0; c < 3; ++c)
      colour[3 * e + c] = static_cast<float>(unit(rng));
  }
  af::ShadedTable table;
  table.Extinction = extinction.data();
  table.Colour = colour.data();
  table.Entries = entries;
  table.Minimum = -100.0;
  table.Scale = (entries - 1) / 1200.0;
  const double termination = 1e-3;
  std::vector<double> segment(W);
  for (int q = 0; q < W; ++q)
    segment[q] = q < 2 ? 0.004 : 0.4 + unit(rng); // lanes 0 and 1 stay live

  struct Run
  {
    double T[W], R[W], G[W], B[W], A[W];
    float Live[W];
    int Terminated = 0;
  } vector{}, scalar{}, oracle{};
  for (Run* r : { &vector, &scalar, &oracle })
    for (int q = 0; q < W; ++q)
    {
      r->T[q] = 1.0;
      r->R[q] = r->G[q] = r->B[q] = r->A[q] = 0.0;
      r->Live[q] = q == 6 ? 0.0f : 1.0f; // lane 6 has terminated already
    }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < N; ++k)
  {
    float values[W];
    double light[W];
    for (int q = 0; q < W; ++q)
    {
      const double v = -300.0 + 1700.0 * unit(rng);
      values[q] = k % 37 == q ? nan : static_cast<float>(v);
      light[q] = 0.2 + unit(rng);
    }
    for (Run* r : { &vector, &scalar })
    {
      af::ShadedClasses classes;
      if (!af::ClassifyShaded(table, values, r->Live, W, classes, r == &vector))
        continue;
      af::ShadedPixels pixels;
      pixels.T = r->T;
      pixels.C[0] = r->R;
      pixels.C[1] = r->G;
      pixels.C[2] = r->B;
      pixels.A = r->A;
      pixels.Live = r->Live;
      pixels.Segment = segment.data();
      r->Terminated += af::CompositeShaded(table, classes, light, W, pixels, termination, r == &vector);
    }
    for (int q = 0; q < W; ++q)
    {
      if (!(oracle.Live[q] > 0.0f))
        continue;
      double t = std::isnan(values[q]) ? 0.0 : (values[q] - table.Minimum) * table.Scale;
      t = std::clamp(t, 0.0, entries - 1.0);
      const int e = std::min(static_cast<int>(t), entries - 2);
      const double f = t - e, tau = (1 - f) * extinction[e] + f * extinction[e + 1];
      if (!(tau > 0.0))
        continue;
      const double a = 1.0 - std::exp(-tau * segment[q]), w = oracle.T[q] * a;
      double* C[3] = { oracle.R, oracle.G, oracle.B };
      for (int c = 0; c < 3; ++c)
        C[c][q] += w * light[q] * ((1 - f) * colour[3 * e + c] + f * colour[3 * e + 3 + c]);
      oracle.A[q] += w;
      oracle.T[q] *= 1.0 - a;
      if (oracle.T[q] < termination)
      {
        oracle.Live[q] = 0.0f;
        ++oracle.Terminated;
      }
    }
  }
  EXPECT_EQ(vector.Terminated, scalar.Terminated);
  EXPECT_EQ(scalar.Terminated, oracle.Terminated);
  EXPECT_GT(oracle.Terminated, 2);
  EXPECT_LT(oracle.Terminated, W - 1); // some rays stay live to the end
  double worst = 0.0;
  for (int q = 0; q < W; ++q)
  {
    const double v[5] = { vector.T[q], vector.R[q], vector.G[q], vector.B[q], vector.A[q] };
    const double s[5] = { scalar.T[q], scalar.R[q], scalar.G[q], scalar.B[q], scalar.A[q] };
    const double o[5] = { oracle.T[q], oracle.R[q], oracle.G[q], oracle.B[q], oracle.A[q] };
    for (int c = 0; c < 5; ++c)
    {
      EXPECT_EQ(v[c], s[c]) << "lane " << q << " channel " << c;
      worst = std::max(worst, std::abs(s[c] - o[c]));
    }
    EXPECT_EQ(vector.Live[q], scalar.Live[q]);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(vector.A[6], 0.0); // the dead lane is untouched
}
