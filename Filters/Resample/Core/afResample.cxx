#include "afResample.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace af
{
namespace
{
constexpr double Pi = 3.14159265358979323846;

// Kernel value at distance x (in input samples) and its half-support.
double Evaluate(Kernel kernel, double x)
{
  const double a = std::abs(x);
  switch (kernel)
  {
    case Kernel::Nearest:
      return a < 0.5 ? 1.0 : (a == 0.5 ? 0.5 : 0.0);
    case Kernel::Linear:
      return a < 1.0 ? 1.0 - a : 0.0;
    case Kernel::CubicBSpline:
      if (a < 1.0)
      {
        return 2.0 / 3.0 - a * a + 0.5 * a * a * a;
      }
      return a < 2.0 ? (2.0 - a) * (2.0 - a) * (2.0 - a) / 6.0 : 0.0;
    case Kernel::CatmullRom:
      if (a < 1.0)
      {
        return 1.5 * a * a * a - 2.5 * a * a + 1.0;
      }
      return a < 2.0 ? -0.5 * a * a * a + 2.5 * a * a - 4.0 * a + 2.0 : 0.0;
    case Kernel::LanczosSinc:
      if (a < 1e-12)
      {
        return 1.0;
      }
      if (a >= 3.0)
      {
        return 0.0;
      }
      return 3.0 * std::sin(Pi * a) * std::sin(Pi * a / 3.0) / (Pi * Pi * a * a);
  }
  return 0.0;
}

double Support(Kernel kernel)
{
  switch (kernel)
  {
    case Kernel::Nearest:
      return 0.5;
    case Kernel::Linear:
      return 1.0;
    case Kernel::CubicBSpline:
    case Kernel::CatmullRom:
      return 2.0;
    case Kernel::LanczosSinc:
      return 3.0;
  }
  return 1.0;
}

} // namespace

const char* KernelName(Kernel kernel)
{
  switch (kernel)
  {
    case Kernel::Nearest:
      return "Nearest";
    case Kernel::Linear:
      return "Linear";
    case Kernel::CubicBSpline:
      return "Cubic B-spline";
    case Kernel::CatmullRom:
      return "Catmull-Rom";
    case Kernel::LanczosSinc:
      return "Lanczos windowed sinc";
  }
  return "Unknown";
}

AxisWeights MakeAxisWeights(Kernel kernel, double start, double step, int count, bool antialias)
{
  AxisWeights w;
  // Downsampling stretches the kernel into a low-pass filter of the output's band.
  const double stretch = (antialias && kernel != Kernel::Nearest && step > 1.0) ? step : 1.0;
  const double support = Support(kernel) * stretch;
  w.TapsPerSample = kernel == Kernel::Nearest ? 1 : static_cast<int>(std::ceil(2.0 * support)) + 1;
  w.First.resize(count);
  w.Weights.assign(static_cast<std::size_t>(count) * w.TapsPerSample, 0.0f);
  w.Identity = true;
  for (int j = 0; j < count; ++j)
  {
    const double u = start + j * step;
    float* weights = &w.Weights[static_cast<std::size_t>(j) * w.TapsPerSample];
    if (kernel == Kernel::Nearest)
    {
      // Round half up, so that the choice does not depend on floating-point noise below 1e-9.
      w.First[j] = static_cast<int>(std::floor(u + 0.5 + 1e-9));
      weights[0] = 1.0f;
      w.Identity = w.Identity && std::abs(u - std::round(u)) < 1e-9;
      continue;
    }
    const int first = static_cast<int>(std::floor(u - support)) + 1;
    w.First[j] = first;
    double sum = 0.0;
    std::vector<double> raw(w.TapsPerSample);
    for (int t = 0; t < w.TapsPerSample; ++t)
    {
      raw[t] = Evaluate(kernel, (first + t - u) / stretch);
      sum += raw[t];
    }
    // Normalise so a constant stays constant (Lanczos' weights sum to 1 only approximately).
    for (int t = 0; t < w.TapsPerSample; ++t)
    {
      weights[t] = static_cast<float>(raw[t] / sum);
    }
    const bool onSample =
      std::abs(u - std::round(u)) < 1e-9 && stretch == 1.0 && kernel != Kernel::CubicBSpline;
    w.Identity = w.Identity && onSample;
  }
  return w;
}

AxisPart PartOfAxis(const AxisWeights& w, int n, int first, int count, bool whole)
{
  AxisPart part;
  part.Weights.TapsPerSample = w.TapsPerSample;
  part.Weights.Identity = w.Identity;
  if (count <= 0)
  {
    return part;
  }
  const int taps = w.TapsPerSample;
  int lo = n - 1, hi = 0;
  bool below = false, above = false, folds = false;
  for (int j = first; j < first + count; ++j)
  {
    for (int t = 0; t < taps; ++t)
    {
      const int raw = w.First[j] + t;
      const int i = MirrorIndex(raw, n);
      lo = std::min(lo, i);
      hi = std::max(hi, i);
      below = below || raw < 0;
      above = above || raw > n - 1;
      // Beyond one reflection the mirror's period is that of the whole axis.
      folds = folds || raw < -(n - 1) || raw > 2 * n - 2;
    }
  }
  // A tap mirrored about an end sample mirrors the same way in a part that reaches that end,
  // and lands on the sample it lands on in the whole axis, which the part holds.
  part.Lo = whole || folds || below ? 0 : lo;
  part.Hi = whole || folds || above ? n - 1 : hi;
  part.Weights.First.resize(count);
  for (int j = 0; j < count; ++j)
  {
    part.Weights.First[j] = w.First[first + j] - part.Lo;
  }
  const auto begin = w.Weights.begin() + static_cast<std::ptrdiff_t>(first) * taps;
  part.Weights.Weights.assign(begin, begin + static_cast<std::ptrdiff_t>(count) * taps);
  return part;
}

std::size_t LineCount(const int dims[3], int axis)
{
  std::size_t n = 1;
  for (int a = 0; a < 3; ++a)
  {
    if (a != axis)
    {
      n *= static_cast<std::size_t>(dims[a]);
    }
  }
  return n;
}

std::size_t WorkItems(const int dims[3], int axis, const AxisWeights& weights)
{
  switch (axis)
  {
    case 0:
      return static_cast<std::size_t>(dims[1]) * dims[2];
    case 1:
      return static_cast<std::size_t>(dims[2]);
    default:
      return weights.First.size();
  }
}

std::size_t PrefilterWorkItems(const int dims[3], int axis)
{
  return axis == 2 ? static_cast<std::size_t>(dims[1]) : (axis == 1 ? dims[2] : LineCount(dims, 0));
}

namespace
{
// out[0..n) = sum_t w[t] * in_t[0..n), the rows or slices `sources` of the taps.
void CombineRows(const float* const* sources, const float* weights, int taps, std::size_t n,
                 float* out)
{
  for (std::size_t x = 0; x < n; ++x)
  {
    out[x] = 0.0f;
  }
  for (int t = 0; t < taps; ++t)
  {
    const float w = weights[t];
    if (w == 0.0f)
    {
      continue;
    }
    const float* in = sources[t];
    for (std::size_t x = 0; x < n; ++x)
    {
      out[x] += w * in[x];
    }
  }
}
} // namespace

void ResampleAxis(const float* input, const int dims[3], int axis, const AxisWeights& w,
                  float* output, std::size_t begin, std::size_t end)
{
  const int count = static_cast<int>(w.First.size());
  const int taps = w.TapsPerSample;
  const std::size_t nx = dims[0], ny = dims[1];
  std::vector<const float*> sources(taps);
  if (axis == 0)
  {
    // Each line is contiguous: gather its taps directly.
    const int n = dims[0];
    for (std::size_t l = begin; l < end; ++l)
    {
      const float* line = input + l * nx;
      float* out = output + l * static_cast<std::size_t>(count);
      for (int j = 0; j < count; ++j)
      {
        const float* weights = &w.Weights[static_cast<std::size_t>(j) * taps];
        const int first = w.First[j];
        double sum = 0.0;
        if (first >= 0 && first + taps <= n)
        {
          for (int t = 0; t < taps; ++t)
          {
            sum += weights[t] * line[first + t];
          }
        }
        else
        {
          for (int t = 0; t < taps; ++t)
          {
            sum += weights[t] * line[MirrorIndex(first + t, n)];
          }
        }
        out[j] = static_cast<float>(sum);
      }
    }
  }
  else if (axis == 1)
  {
    // Within each z-slice, output row j combines whole input rows.
    for (std::size_t z = begin; z < end; ++z)
    {
      const float* slice = input + z * nx * ny;
      float* out = output + z * nx * static_cast<std::size_t>(count);
      for (int j = 0; j < count; ++j)
      {
        for (int t = 0; t < taps; ++t)
        {
          sources[t] = slice + static_cast<std::size_t>(MirrorIndex(w.First[j] + t, dims[1])) * nx;
        }
        CombineRows(sources.data(), &w.Weights[static_cast<std::size_t>(j) * taps], taps, nx,
                    out + j * nx);
      }
    }
  }
  else
  {
    // Output slice k combines whole input slices.
    const std::size_t slice = nx * ny;
    for (std::size_t k = begin; k < end; ++k)
    {
      for (int t = 0; t < taps; ++t)
      {
        sources[t] = input + static_cast<std::size_t>(MirrorIndex(w.First[k] + t, dims[2])) * slice;
      }
      CombineRows(sources.data(), &w.Weights[k * taps], taps, slice, output + k * slice);
    }
  }
}

namespace
{
constexpr double BSplinePole = -0.26794919243112270; // sqrt(3) - 2

// The recursive B-spline prefilter on `width` interleaved signals of length n: element i of signal
// s is data[i * stride + s]. Mirror boundaries; the causal start sums the pole's powers.
void PrefilterInterleaved(float* data, int n, std::size_t stride, std::size_t width,
                          std::vector<double>& c)
{
  const double z = BSplinePole;
  const double gain = (1.0 - z) * (1.0 - 1.0 / z);
  const int horizon =
    std::min(n, static_cast<int>(std::ceil(std::log(1e-10) / std::log(std::abs(z)))));
  c.resize(static_cast<std::size_t>(n) * width);
  for (int i = 0; i < n; ++i)
  {
    const float* row = data + i * stride;
    double* ci = &c[static_cast<std::size_t>(i) * width];
    for (std::size_t s = 0; s < width; ++s)
    {
      ci[s] = row[s] * gain;
    }
  }
  std::vector<double> sum(c.begin(), c.begin() + static_cast<long>(width));
  if (horizon < n)
  {
    // A long signal: the pole's powers have died out (1e-10) before the far end.
    double zk = z;
    for (int k = 1; k < horizon; ++k)
    {
      const double* ck = &c[static_cast<std::size_t>(k) * width];
      for (std::size_t s = 0; s < width; ++s)
      {
        sum[s] += zk * ck[s];
      }
      zk *= z;
    }
  }
  else
  {
    // A short signal: sum one period (2n - 2) of its mirrored extension exactly,
    // c+(0) = [c0 + z^(n-1) c(n-1) + sum_{k=1}^{n-2} (z^k + z^(2n-2-k)) c(k)] / (1 - z^(2n-2)).
    const double zPeriod = std::pow(z, 2 * n - 2);
    for (int k = 1; k < n; ++k)
    {
      const double weight =
        k == n - 1 ? std::pow(z, n - 1) : std::pow(z, k) + std::pow(z, 2 * n - 2 - k);
      const double* ck = &c[static_cast<std::size_t>(k) * width];
      for (std::size_t s = 0; s < width; ++s)
      {
        sum[s] += weight * ck[s];
      }
    }
    for (std::size_t s = 0; s < width; ++s)
    {
      sum[s] /= 1.0 - zPeriod;
    }
  }
  std::copy(sum.begin(), sum.end(), c.begin());
  for (int i = 1; i < n; ++i)
  {
    double* ci = &c[static_cast<std::size_t>(i) * width];
    const double* cp = ci - width;
    for (std::size_t s = 0; s < width; ++s)
    {
      ci[s] += z * cp[s];
    }
  }
  double* last = &c[static_cast<std::size_t>(n - 1) * width];
  const double* before = last - width;
  for (std::size_t s = 0; s < width; ++s)
  {
    last[s] = (z / (z * z - 1.0)) * (z * before[s] + last[s]);
  }
  for (int i = n - 2; i >= 0; --i)
  {
    double* ci = &c[static_cast<std::size_t>(i) * width];
    const double* cn = ci + width;
    for (std::size_t s = 0; s < width; ++s)
    {
      ci[s] = z * (cn[s] - ci[s]);
    }
  }
  for (int i = 0; i < n; ++i)
  {
    float* row = data + i * stride;
    const double* ci = &c[static_cast<std::size_t>(i) * width];
    for (std::size_t s = 0; s < width; ++s)
    {
      row[s] = static_cast<float>(ci[s]);
    }
  }
}
} // namespace

void BSplinePrefilterAxis(float* volume, const int dims[3], int axis, std::size_t begin,
                          std::size_t end)
{
  const int n = dims[axis];
  if (n < 2)
  {
    return;
  }
  const std::size_t nx = dims[0], ny = dims[1];
  std::vector<double> work;
  for (std::size_t item = begin; item < end; ++item)
  {
    switch (axis)
    {
      case 0: // one line, its samples one apart
        PrefilterInterleaved(volume + item * nx, n, 1, 1, work);
        break;
      case 1: // one z-slice: its rows are nx interleaved signals along y
        PrefilterInterleaved(volume + item * nx * ny, n, nx, nx, work);
        break;
      default: // row y of the xy plane: nx interleaved signals along z
        PrefilterInterleaved(volume + item * nx, n, nx * ny, nx, work);
        break;
    }
  }
}
} // namespace af
