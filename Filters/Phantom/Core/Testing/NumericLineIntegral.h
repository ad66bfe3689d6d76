// Test helper: an independent numeric line integral of a piecewise-constant function.
#pragma once

#include <cmath>
#include <functional>

namespace af::testing
{
/// Integrate g(t) over [t0, t1] for a g that is constant between isolated jumps: march in steps of
/// h and place every jump by bisection to 1e-12 mm. Features thinner than h may be missed.
inline double IntegratePiecewiseConstant(const std::function<double(double)>& g, double t0,
                                         double t1, double h)
{
  double total = 0.0;
  double a = t0;
  double ga = g(a);
  while (a < t1)
  {
    const double b = std::min(a + h, t1);
    const double gb = g(b);
    if (gb == ga)
    {
      total += ga * (b - a);
    }
    else
    {
      // Find the jump in (a, b] and split the step there.
      double lo = a, hi = b;
      while (hi - lo > 1e-12)
      {
        const double mid = 0.5 * (lo + hi);
        (g(mid) == ga ? lo : hi) = mid;
      }
      total += ga * (hi - a) + gb * (b - hi);
    }
    a = b;
    ga = gb;
  }
  return total;
}
} // namespace af::testing
