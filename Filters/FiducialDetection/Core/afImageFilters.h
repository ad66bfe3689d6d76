/**
 * @file afImageFilters.h
 * @brief Sampled Gaussian derivative kernels and separable convolution of row-major images, shared
 * by the angiogram detectors.
 */
#pragma once

#include <vector>

namespace af
{
/// Gaussian and its second derivative, sampled at integers within 4 sigma. The first sums to 1;
/// the second sums to 0 and has sum(x^2 g'') = 2, so it differentiates a parabola exactly.
void GaussianKernels(double sigma, std::vector<double>& g, std::vector<double>& g2);

/// out[u] = sum over t of k[t + half] in[u + t] along rows (axis 0) or columns (axis 1), edge pixels
/// repeated (a correlation; the same as a convolution for the symmetric kernels above).
void Convolve(const std::vector<double>& in, int w, int h, const std::vector<double>& k, int axis,
              std::vector<double>& out);
} // namespace af
