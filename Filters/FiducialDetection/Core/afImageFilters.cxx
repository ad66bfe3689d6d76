#include "afImageFilters.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace af
{
void GaussianKernels(double sigma, std::vector<double>& g, std::vector<double>& g2)
{
  const int half = static_cast<int>(std::ceil(4.0 * sigma));
  g.assign(2 * half + 1, 0.0);
  g2.assign(2 * half + 1, 0.0);
  double sum = 0.0;
  for (int x = -half; x <= half; ++x)
  {
    g[x + half] = std::exp(-0.5 * x * x / (sigma * sigma));
    sum += g[x + half];
  }
  double mean = 0.0;
  for (int x = -half; x <= half; ++x)
  {
    g[x + half] /= sum;
    g2[x + half] = g[x + half] * (x * x / std::pow(sigma, 4) - 1.0 / (sigma * sigma));
    mean += g2[x + half] / g2.size();
  }
  double moment = 0.0;
  for (int x = -half; x <= half; ++x)
  {
    g2[x + half] -= mean;
    moment += x * x * g2[x + half];
  }
  for (double& k : g2)
  {
    k *= 2.0 / moment;
  }
}

void Convolve(const std::vector<double>& in, int w, int h, const std::vector<double>& k, int axis,
              std::vector<double>& out)
{
  const int half = static_cast<int>(k.size() / 2);
  out.assign(in.size(), 0.0);
  if (axis == 0)
  {
    std::vector<double> padded(w + 2 * half);
    for (int v = 0; v < h; ++v)
    {
      const double* row = in.data() + static_cast<std::size_t>(v) * w;
      for (int u = -half; u < w + half; ++u)
      {
        padded[u + half] = row[std::clamp(u, 0, w - 1)];
      }
      double* target = out.data() + static_cast<std::size_t>(v) * w;
      for (int u = 0; u < w; ++u)
      {
        double sum = 0.0;
        for (std::size_t t = 0; t < k.size(); ++t)
        {
          sum += k[t] * padded[u + t];
        }
        target[u] = sum;
      }
    }
    return;
  }
  for (int v = 0; v < h; ++v)
  {
    double* target = out.data() + static_cast<std::size_t>(v) * w;
    for (int t = -half; t <= half; ++t)
    {
      const double weight = k[t + half];
      const double* row = in.data() + static_cast<std::size_t>(std::clamp(v + t, 0, h - 1)) * w;
      for (int u = 0; u < w; ++u)
      {
        target[u] += weight * row[u];
      }
    }
  }
}
} // namespace af
