#include "afResample.h"
#include "afVolumeResampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace af
{
namespace
{
const Kernel AllKernels[] = { Kernel::Nearest, Kernel::Linear, Kernel::CubicBSpline,
                              Kernel::CatmullRom, Kernel::LanczosSinc };

// Resample a 1D signal (as an n x 1 x 1 volume) along x.
std::vector<float> Resample1D(std::vector<float> signal, Kernel kernel, double start, double step,
                              int count)
{
  const int dims[3] = { static_cast<int>(signal.size()), 1, 1 };
  if (kernel == Kernel::CubicBSpline && step <= 1.0)
  {
    BSplinePrefilterAxis(signal.data(), dims, 0, 0, 1);
  }
  const AxisWeights w = MakeAxisWeights(kernel, start, step, count);
  std::vector<float> out(count);
  ResampleAxis(signal.data(), dims, 0, w, out.data(), 0, 1);
  return out;
}

std::vector<float> Cosine(int n, double cyclesPerSample, double phase = 0.3)
{
  std::vector<float> s(n);
  for (int i = 0; i < n; ++i)
  {
    s[i] = static_cast<float>(std::cos(2 * 3.14159265358979 * cyclesPerSample * i + phase));
  }
  return s;
}
} // namespace

TEST(Resample, EveryKernelKeepsAConstant)
{
  for (Kernel k : AllKernels)
  {
    const std::vector<float> out = Resample1D(std::vector<float>(40, 7.5f), k, 0.37, 0.61, 50);
    for (float v : out)
    {
      EXPECT_NEAR(v, 7.5f, 2e-5) << KernelName(k);
    }
  }
}

TEST(Resample, InterpolatingKernelsReproduceTheSamples)
{
  const std::vector<float> s = Cosine(64, 0.17);
  for (Kernel k : AllKernels)
  {
    const std::vector<float> out = Resample1D(s, k, 0.0, 1.0, 64);
    for (int i = 0; i < 64; ++i)
    {
      EXPECT_NEAR(out[i], s[i], k == Kernel::CubicBSpline ? 1e-5 : 0.0)
        << KernelName(k) << " " << i;
    }
  }
}

TEST(Resample, BSplineReproducesTheSamplesOfShortAxes)
{
  // Axes shorter than the prefilter's horizon (a few slices) start the recursion from the exact
  // sum over the mirrored period, so the samples come back to float rounding.
  for (int n = 2; n <= 24; ++n)
  {
    std::vector<float> s(n);
    for (int i = 0; i < n; ++i)
    {
      s[i] = static_cast<float>(1000.0 * std::sin(1.7 * i * i + n));
    }
    const std::vector<float> out = Resample1D(s, Kernel::CubicBSpline, 0.0, 1.0, n);
    for (int i = 0; i < n; ++i)
    {
      ASSERT_NEAR(out[i], s[i], 1e-3) << "n = " << n << ", sample " << i;
    }
  }
}

TEST(Resample, BandLimitedSignalIsReproducedWithinEachKernelsBound)
{
  // A cosine of 0.1 cycles per sample, sampled half-way between samples (the worst place),
  // away from the ends. Bounds are the measured errors rounded up.
  struct Bound
  {
    Kernel K;
    double MaxError;
  };
  const Bound bounds[] = { { Kernel::Nearest, 0.31 },
                           { Kernel::Linear, 0.05 },
                           { Kernel::CubicBSpline, 0.0006 },
                           { Kernel::CatmullRom, 0.005 },
                           { Kernel::LanczosSinc, 0.005 } };
  const int n = 128;
  const std::vector<float> s = Cosine(n, 0.1);
  for (const Bound& b : bounds)
  {
    const std::vector<float> out = Resample1D(s, b.K, 0.5, 1.0, n - 1);
    double worst = 0.0;
    for (int j = 10; j < n - 11; ++j)
    {
      const double exact = std::cos(2 * 3.14159265358979 * 0.1 * (j + 0.5) + 0.3);
      worst = std::max(worst, std::abs(out[j] - exact));
    }
    std::printf("%-24s max error %.5f at 0.1 cycles/sample, half-sample shift\n", KernelName(b.K),
                worst);
    EXPECT_LT(worst, b.MaxError) << KernelName(b.K);
  }
}

TEST(Resample, DownsamplingSuppressesFrequenciesAboveTheNewNyquist)
{
  // 0.4 cycles per input sample aliases when every second sample is kept; the stretched kernels
  // must remove most of it.
  const std::vector<float> s = Cosine(200, 0.4);
  for (Kernel k : { Kernel::Linear, Kernel::CubicBSpline, Kernel::CatmullRom, Kernel::LanczosSinc })
  {
    const std::vector<float> out = Resample1D(s, k, 0.5, 2.0, 99);
    double energy = 0.0;
    for (int j = 10; j < 89; ++j)
    {
      energy = std::max(energy, static_cast<double>(std::abs(out[j])));
    }
    EXPECT_LT(energy, 0.35) << KernelName(k);
  }
}

TEST(Resample, PrefilterAlongEveryAxisMatchesTheOneDimensionalFilter)
{
  // Prefiltering a volume along y or z must equal prefiltering each line on its own.
  const int dims[3] = { 4, 9, 11 };
  std::vector<float> v(4 * 9 * 11);
  for (std::size_t n = 0; n < v.size(); ++n)
  {
    v[n] = static_cast<float>(std::sin(0.7 * n) + 0.1 * n);
  }
  for (int axis = 1; axis < 3; ++axis)
  {
    std::vector<float> volume = v;
    BSplinePrefilterAxis(volume.data(), dims, axis, 0, PrefilterWorkItems(dims, axis));
    for (int x = 0; x < 4; ++x)
    {
      for (int other = 0; other < (axis == 1 ? 11 : 9); ++other)
      {
        std::vector<float> line(dims[axis]);
        for (int i = 0; i < dims[axis]; ++i)
        {
          const int y = axis == 1 ? i : other, z = axis == 1 ? other : i;
          line[i] = v[x + 4 * (y + 9 * z)];
        }
        const int lineDims[3] = { dims[axis], 1, 1 };
        BSplinePrefilterAxis(line.data(), lineDims, 0, 0, 1);
        for (int i = 0; i < dims[axis]; ++i)
        {
          const int y = axis == 1 ? i : other, z = axis == 1 ? other : i;
          ASSERT_NEAR(volume[x + 4 * (y + 9 * z)], line[i], 1e-5) << axis;
        }
      }
    }
  }
}

TEST(Resample, AxesOfAVolumeResampleIndependently)
{
  // A 3D volume x + 10 y + 100 z is linear, so linear interpolation is exact along every axis.
  const int dims[3] = { 5, 6, 7 };
  std::vector<float> v(5 * 6 * 7);
  for (int z = 0; z < 7; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 5; ++x)
        v[x + 5 * (y + 6 * z)] = static_cast<float>(x + 10 * y + 100 * z);
  for (int axis = 0; axis < 3; ++axis)
  {
    const AxisWeights w = MakeAxisWeights(Kernel::Linear, 0.25, 0.5, 2 * dims[axis] - 2);
    int out[3] = { dims[0], dims[1], dims[2] };
    out[axis] = 2 * dims[axis] - 2;
    std::vector<float> r(static_cast<std::size_t>(out[0]) * out[1] * out[2]);
    ResampleAxis(v.data(), dims, axis, w, r.data(), 0, WorkItems(dims, axis, w));
    const double scale[3] = { 1, 10, 100 };
    for (int z = 0; z < out[2]; ++z)
      for (int y = 0; y < out[1]; ++y)
        for (int x = 0; x < out[0]; ++x)
        {
          double c[3] = { double(x), double(y), double(z) };
          c[axis] = 0.25 + 0.5 * c[axis];
          const double expected = c[0] * scale[0] + c[1] * scale[1] + c[2] * scale[2];
          ASSERT_NEAR(r[x + out[0] * (y + out[1] * z)], expected, 1e-3) << axis;
        }
  }
}

namespace
{
// Serial runner for the resampling's passes (the filter runs them on threads).
bool Serially(std::size_t items, double, double,
              const std::function<void(std::size_t, std::size_t)>& work)
{
  work(0, items);
  return true;
}

// Whether `piece` (x fastest over `extent`) holds the values of `whole` (x fastest over dims
// `dims`) there, bit for bit; the first difference is reported with `what`.
::testing::AssertionResult PieceOfWhole(const std::vector<float>& whole, const int dims[3],
                                        const int extent[6], const std::vector<float>& piece,
                                        const std::string& what)
{
  const int n[3] = { extent[1] - extent[0] + 1, extent[3] - extent[2] + 1,
                     extent[5] - extent[4] + 1 };
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x)
      {
        const std::size_t w = static_cast<std::size_t>(extent[0] + x) +
          static_cast<std::size_t>(dims[0]) *
            (extent[2] + y + static_cast<std::size_t>(dims[1]) * (extent[4] + z));
        const float p = piece[x + n[0] * (y + static_cast<std::size_t>(n[1]) * z)];
        if (!(whole[w] == p))
        {
          return ::testing::AssertionFailure()
            << what << " at " << x << "," << y << "," << z << ": " << p << " against " << whole[w];
        }
      }
  return ::testing::AssertionSuccess();
}

// The input samples `piece` reads, cut out of a whole volume of `dims`.
std::vector<float> PieceInput(const std::vector<float>& volume, const int dims[3],
                              const IsotropicPiece& piece)
{
  const std::array<int, 3> n = piece.InputDimensions();
  std::vector<float> out;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x)
      {
        const std::size_t i = static_cast<std::size_t>(piece.Input[0] + x) +
          static_cast<std::size_t>(dims[0]) *
            (piece.Input[2] + y + static_cast<std::size_t>(dims[1]) * (piece.Input[4] + z));
        out.push_back(volume[i]);
      }
  return out;
}
} // namespace

TEST(Resample, PartOfAnAxisReadsWhatItsSamplesNeedAndGivesTheSameBits)
{
  std::mt19937 random(7);
  for (Kernel kernel : AllKernels)
  {
    for (int n : { 1, 2, 3, 5, 17, 40 })
    {
      for (double step : { 0.3, 1.0, 1.7, 4.5 })
      {
        std::vector<float> signal(n);
        std::uniform_real_distribution<float> value(-100.0f, 100.0f);
        for (float& v : signal)
        {
          v = value(random);
        }
        const int count = std::max(1, static_cast<int>(n / step));
        const double start = 0.5 * (n - 1) - 0.5 * (count - 1) * step;
        const AxisWeights whole = MakeAxisWeights(kernel, start, step, count);
        const int dims[3] = { n, 1, 1 };
        std::vector<float> reference(count);
        ResampleAxis(signal.data(), dims, 0, whole, reference.data(), 0, 1);
        for (int first = 0; first < count; ++first)
        {
          for (int last = first; last < count; last += 1 + count / 5)
          {
            const AxisPart part = PartOfAxis(whole, n, first, last - first + 1, false);
            ASSERT_LE(0, part.Lo);
            ASSERT_LE(part.Lo, part.Hi);
            ASSERT_LT(part.Hi, n);
            const int partDims[3] = { part.Hi - part.Lo + 1, 1, 1 };
            std::vector<float> out(last - first + 1);
            ResampleAxis(signal.data() + part.Lo, partDims, 0, part.Weights, out.data(), 0, 1);
            for (int j = first; j <= last; ++j)
            {
              ASSERT_EQ(reference[j], out[j - first])
                << KernelName(kernel) << " n " << n << " step " << step << " samples " << first
                << ".." << last << " read " << part.Lo << ".." << part.Hi;
            }
          }
        }
      }
    }
  }
}

TEST(Resample, PiecesOfAnIsotropicResamplingEqualTheWholeBitForBit)
{
  // Every kernel, up- and downsampled axes, short axes (mirrored more than once), pieces at the
  // edges and inside, split along any axis as ParaView's extent translator splits.
  std::mt19937 random(11);
  std::uniform_real_distribution<float> value(-1000.0f, 3000.0f);
  const int shapes[][3] = { { 9, 7, 5 }, { 2, 12, 3 }, { 16, 1, 11 } };
  const double spacings[][3] = { { 1.0, 1.0, 2.5 }, { 0.7, 1.3, 0.4 }, { 3.0, 1.0, 1.0 } };
  for (const auto& shape : shapes)
  {
    for (const auto& spacing : spacings)
    {
      GridGeometry grid;
      grid.Dimensions = { shape[0], shape[1], shape[2] };
      grid.Spacing = Vec3(spacing[0], spacing[1], spacing[2]);
      std::vector<float> volume(static_cast<std::size_t>(shape[0]) * shape[1] * shape[2]);
      for (float& v : volume)
      {
        v = value(random);
      }
      for (double voxelSize : { 0.0, 0.9, 2.2 })
      {
        IsotropicPlan plan;
        std::string error;
        ASSERT_TRUE(PlanIsotropicResample(grid, voxelSize, plan, error)) << error;
        const auto& out = plan.Output.Dimensions;
        for (Kernel kernel : AllKernels)
        {
          for (bool antialias : { true, false })
          {
            const int all[6] = { 0, out[0] - 1, 0, out[1] - 1, 0, out[2] - 1 };
            const IsotropicPiece whole = PlanIsotropicPiece(plan, shape, kernel, antialias, all);
            const int wholeInput[6] = { 0, shape[0] - 1, 0, shape[1] - 1, 0, shape[2] - 1 };
            std::vector<float> reference(static_cast<std::size_t>(out[0]) * out[1] * out[2]);
            ASSERT_TRUE(
              ResampleIsotropicPiece(volume.data(), wholeInput, whole, reference.data(), Serially));
            for (int trial = 0; trial < 6; ++trial)
            {
              int extent[6];
              for (int a = 0; a < 3; ++a)
              {
                std::uniform_int_distribution<int> index(0, out[a] - 1);
                const int i = index(random), j = index(random);
                extent[2 * a] = std::min(i, j);
                extent[2 * a + 1] = trial == 0 ? out[a] - 1 : std::max(i, j);
              }
              const IsotropicPiece piece =
                PlanIsotropicPiece(plan, shape, kernel, antialias, extent);
              // From just the samples the piece reads, and from the whole input.
              const std::vector<float> input = PieceInput(volume, shape, piece);
              const std::array<int, 3> n = piece.OutputDimensions();
              std::vector<float> result(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
              const bool fromWhole = trial % 2 == 1;
              ASSERT_TRUE(ResampleIsotropicPiece(fromWhole ? volume.data() : input.data(),
                                                 fromWhole ? wholeInput : piece.Input.data(), piece,
                                                 result.data(), Serially));
              std::ostringstream what;
              what << KernelName(kernel) << " voxel size " << voxelSize
                   << (fromWhole ? " from the whole input" : "");
              ASSERT_TRUE(PieceOfWhole(reference, out.data(), extent, result, what.str()));
            }
          }
        }
      }
    }
  }
}

namespace
{
// The isotropic resampling of an n^3 grid of 1 mm voxels.
IsotropicPlan PlanOfCube(int n, double voxelSize)
{
  GridGeometry grid;
  grid.Dimensions = { n, n, n };
  IsotropicPlan plan;
  std::string error;
  EXPECT_TRUE(PlanIsotropicResample(grid, voxelSize, plan, error)) << error;
  return plan;
}
} // namespace

TEST(Resample, AnEmptyPieceReadsNothing)
{
  const int dims[3] = { 4, 4, 4 };
  const int nothing[6] = { 0, -1, 0, -1, 0, -1 };
  const IsotropicPiece piece =
    PlanIsotropicPiece(PlanOfCube(4, 0.5), dims, Kernel::Linear, true, nothing);
  EXPECT_TRUE(piece.Empty());
  EXPECT_EQ(piece.InputDimensions(), (std::array<int, 3>{ 0, 0, 0 }));
}

TEST(Resample, APieceRefusesAnInputThatLacksWhatItReads)
{
  const int dims[3] = { 8, 8, 8 };
  const int extent[6] = { 0, 15, 0, 15, 0, 3 };
  const IsotropicPiece piece =
    PlanIsotropicPiece(PlanOfCube(8, 0.5), dims, Kernel::Linear, true, extent);
  const int half[6] = { 0, 7, 0, 7, 0, 0 }; // one slice: the piece reads more
  std::vector<float> input(64, 1.0f), output(16 * 16 * 4);
  EXPECT_FALSE(piece.ReadsWithin(half));
  EXPECT_FALSE(ResampleIsotropicPiece(input.data(), half, piece, output.data(), Serially));
}

TEST(Resample, PiecesOfAGantryTiltCorrectionEqualTheWholeBitForBit)
{
  // Tilts about either axis, every extent rule and kernel, pieces at the edges and inside.
  std::mt19937 random(5);
  std::uniform_real_distribution<float> value(-1000.0f, 3000.0f);
  GridGeometry grid;
  grid.Dimensions = { 13, 11, 7 };
  grid.Spacing = Vec3(0.8, 0.9, 2.5);
  std::vector<float> volume(13 * 11 * 7);
  for (float& v : volume)
  {
    v = value(random);
  }
  const Kernel kernels[] = { Kernel::Nearest, Kernel::Linear, Kernel::CubicBSpline,
                             Kernel::CatmullRom, Kernel::LanczosSinc };
  for (int axis : { 0, 1 })
  {
    for (double tilt : { 0.0, 17.0, -25.0 })
    {
      for (TiltExtent rule :
           { TiltExtent::KeepGrid, TiltExtent::CropToData, TiltExtent::PadToData })
      {
        TiltCorrectionPlan plan;
        std::string error;
        ASSERT_TRUE(PlanTiltCorrection(grid, true, tilt, axis, rule, plan, error)) << error;
        const auto& out = plan.Output.Dimensions;
        for (Kernel kernel : kernels)
        {
          std::vector<float> whole(static_cast<std::size_t>(out[0]) * out[1] * out[2]);
          CorrectTiltSlices(volume.data(), grid, plan, kernel, -7.0f, 0, out[2], whole.data());
          for (int trial = 0; trial < 5; ++trial)
          {
            int extent[6];
            for (int a = 0; a < 3; ++a)
            {
              std::uniform_int_distribution<int> index(0, out[a] - 1);
              const int i = index(random), j = index(random);
              extent[2 * a] = trial == 0 ? 0 : std::min(i, j);
              extent[2 * a + 1] = trial == 0 ? out[a] - 1 : std::max(i, j);
            }
            const int n[3] = { extent[1] - extent[0] + 1, extent[3] - extent[2] + 1,
                               extent[5] - extent[4] + 1 };
            std::vector<float> piece(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
            const float* slab = volume.data() + static_cast<std::size_t>(13 * 11) * extent[4];
            CorrectTiltPiece(slab, grid, plan, kernel, -7.0f, extent, extent[4], extent[5] + 1,
                             piece.data());
            std::ostringstream what;
            what << KernelName(kernel) << " tilt " << tilt << " about " << axis;
            ASSERT_TRUE(PieceOfWhole(whole, out.data(), extent, piece, what.str()));
          }
        }
      }
    }
  }
}
} // namespace af
