#include "afDepthSegments.h"

#include <algorithm>
#include <cmath>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace af
{
SegmentBounds EvenSegments(int parts)
{
  SegmentBounds bounds(std::max(1, parts) + 1);
  for (std::size_t r = 0; r < bounds.size(); ++r)
  {
    bounds[r] = static_cast<double>(r) / (bounds.size() - 1);
  }
  return bounds;
}

void SegmentSlices(int slices, const SegmentBounds& bounds, int part, int& first, int& last)
{
  first = 0;
  last = -1;
  if (slices < 1 || part < 0 || part + 1 >= static_cast<int>(bounds.size()))
  {
    return;
  }
  // Slices from the nearest: [near, far) of the segment; the last segment ends at the farthest.
  const auto from = [&](std::size_t r)
  {
    if (r + 1 == bounds.size())
    {
      return slices;
    }
    const double f = std::clamp(bounds[r], 0.0, 1.0);
    return r == 0 ? 0 : static_cast<int>(std::lround(f * slices));
  };
  const int nearer = from(part), farther = std::max(nearer, from(part + 1));
  last = slices - 1 - nearer;
  first = slices - farther;
}

SegmentBounds BalanceSegments(const SegmentBounds& bounds, const std::vector<double>& samples,
                              double least)
{
  const std::size_t parts = samples.size();
  if (parts < 2 || bounds.size() != parts + 1)
  {
    return bounds;
  }
  double total = 0.0;
  for (double s : samples)
  {
    if (!(s >= 0.0) || !std::isfinite(s))
    {
      return bounds;
    }
    total += s;
  }
  if (!(total > 0.0))
  {
    return bounds;
  }
  // The depth at which the samples reach r / parts of their total, each segment's spread evenly.
  SegmentBounds target(parts + 1);
  target[0] = 0.0;
  target[parts] = 1.0;
  double below = 0.0; // samples in the segments before s
  std::size_t s = 0;
  for (std::size_t r = 1; r < parts; ++r)
  {
    const double wanted = total * r / parts;
    while (s + 1 < parts && below + samples[s] < wanted)
    {
      below += samples[s];
      ++s;
    }
    const double share = samples[s] > 0.0 ? (wanted - below) / samples[s] : 0.5;
    target[r] = bounds[s] + std::clamp(share, 0.0, 1.0) * (bounds[s + 1] - bounds[s]);
  }
  // Three quarters of the way, then at least `least` of the depth each (as far as the parts
  // allow).
  const double gap = std::min(least, 1.0 / parts);
  SegmentBounds next(parts + 1);
  next[0] = 0.0;
  next[parts] = 1.0;
  for (std::size_t r = 1; r < parts; ++r)
  {
    next[r] = bounds[r] + 0.75 * (target[r] - bounds[r]);
  }
  for (std::size_t r = 1; r < parts; ++r)
  {
    next[r] = std::max(next[r], next[r - 1] + gap);
  }
  for (std::size_t r = parts - 1; r >= 1; --r)
  {
    next[r] = std::min(next[r], next[r + 1] - gap);
  }
  return next;
}

void JoinBehind(float* nearer, const float* farther, int components, std::size_t pixels)
{
  const std::size_t values = pixels * components;
  if (components == 1)
  {
    for (std::size_t i = 0; i < values; ++i)
    {
      nearer[i] += farther[i];
    }
    return;
  }
  for (std::size_t i = 0; i < values; i += 4)
  {
#ifdef __SSE2__
    // A pixel's four values at once: the same arithmetic as below, three to four times faster
    // than what the compiler makes of the loop.
    const __m128 joined = _mm_loadu_ps(nearer + i);
    const __m128 through = _mm_sub_ps(_mm_set1_ps(1.0f), _mm_shuffle_ps(joined, joined, 0xFF));
    _mm_storeu_ps(nearer + i, _mm_add_ps(joined, _mm_mul_ps(through, _mm_loadu_ps(farther + i))));
#else
    const float through = 1.0f - nearer[i + 3];
    for (int c = 0; c < 4; ++c)
    {
      nearer[i + c] += through * farther[i + c];
    }
#endif
  }
}

void CompositeSegments(const std::vector<const float*>& segments, int components,
                       std::size_t pixels, float* out)
{
  const std::size_t values = pixels * components;
  if (segments.empty())
  {
    std::fill(out, out + values, 0.0f);
    return;
  }
  std::copy(segments[0], segments[0] + values, out);
  for (std::size_t s = 1; s < segments.size(); ++s)
  {
    JoinBehind(out, segments[s], components, pixels);
  }
}
} // namespace af
