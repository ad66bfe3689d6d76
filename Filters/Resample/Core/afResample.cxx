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

// Whole-sample mirror boundary (..., s[1], s[0], s[1], ...), the boundary the B-spline prefilter
// assumes, so that prefiltered coefficients reproduce the samples up to the edges.
inline int Mirror(int i, int n)
{
  if (n == 1)
  {
    return 0;
  }
  const int period = 2 * n - 2;
  i %= period;
  if (i < 0)
  {
    i += period;
  }
  return i < n ? i : period - i;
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

namespace
{
// Offsets of line `line` and the stride along `axis` in a volume of `dims`.
void LineLayout(const int dims[3], int axis, std::size_t line, std::size_t& base,
                std::size_t& stride)
{
  const std::size_t nx = dims[0], ny = dims[1];
  switch (axis)
  {
    case 0:
      base = line * nx; // line = y + ny * z
      stride = 1;
      break;
    case 1:
    {
      const std::size_t x = line % nx, z = line / nx;
      base = x + nx * ny * z;
      stride = nx;
      break;
    }
    default:
      base = line; // line = x + nx * y
      stride = nx * ny;
      break;
  }
}
} // namespace

void ResampleAxis(const float* input, const int dims[3], int axis, const AxisWeights& w,
                  float* output, std::size_t lineBegin, std::size_t lineEnd)
{
  int outDims[3] = { dims[0], dims[1], dims[2] };
  outDims[axis] = static_cast<int>(w.First.size());
  const int n = dims[axis];
  const int count = outDims[axis];
  const int taps = w.TapsPerSample;
  std::vector<float> line(n);
  for (std::size_t l = lineBegin; l < lineEnd; ++l)
  {
    std::size_t inBase, inStride, outBase, outStride;
    LineLayout(dims, axis, l, inBase, inStride);
    LineLayout(outDims, axis, l, outBase, outStride);
    for (int i = 0; i < n; ++i)
    {
      line[i] = input[inBase + i * inStride];
    }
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
          sum += weights[t] * line[Mirror(first + t, n)];
        }
      }
      output[outBase + j * outStride] = static_cast<float>(sum);
    }
  }
}

void BSplinePrefilterAxis(float* volume, const int dims[3], int axis, std::size_t lineBegin,
                          std::size_t lineEnd)
{
  const int n = dims[axis];
  if (n < 2)
  {
    return;
  }
  const double z = std::sqrt(3.0) - 2.0;
  const double gain = (1.0 - z) * (1.0 - 1.0 / z);
  // Terms of the causal initialisation (mirror boundary) until z^k is negligible.
  const int horizon =
    std::min(n, static_cast<int>(std::ceil(std::log(1e-10) / std::log(std::abs(z)))));
  std::vector<double> c(n);
  for (std::size_t l = lineBegin; l < lineEnd; ++l)
  {
    std::size_t base, stride;
    LineLayout(dims, axis, l, base, stride);
    for (int i = 0; i < n; ++i)
    {
      c[i] = volume[base + i * stride] * gain;
    }
    double zk = z, sum = c[0];
    for (int k = 1; k < horizon; ++k)
    {
      sum += zk * c[k];
      zk *= z;
    }
    c[0] = sum;
    for (int i = 1; i < n; ++i)
    {
      c[i] += z * c[i - 1];
    }
    c[n - 1] = (z / (z * z - 1.0)) * (z * c[n - 2] + c[n - 1]);
    for (int i = n - 2; i >= 0; --i)
    {
      c[i] = z * (c[i + 1] - c[i]);
    }
    for (int i = 0; i < n; ++i)
    {
      volume[base + i * stride] = static_cast<float>(c[i]);
    }
  }
}
} // namespace af
