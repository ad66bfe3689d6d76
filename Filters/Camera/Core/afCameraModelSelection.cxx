#include "afCameraModelSelection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace af
{
namespace
{
constexpr double Tiny = 1e-300;
constexpr double Epsilon = 1e-14;
constexpr int MaxTerms = 500;

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a).
double UpperGammaQ(double a, double x)
{
  if (!(x > 0))
  {
    return 1.0;
  }
  const double front = std::exp(-x + a * std::log(x) - std::lgamma(a));
  if (x < a + 1.0)
  {
    // The series of P(a, x) converges fast below the mode.
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < MaxTerms && std::abs(term) > Epsilon * std::abs(sum); ++n)
    {
      term *= x / (a + n);
      sum += term;
    }
    return std::max(0.0, 1.0 - sum * front);
  }
  // The continued fraction of Q(a, x) (modified Lentz) converges fast above it.
  double b = x + 1.0 - a, c = 1.0 / Tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < MaxTerms; ++i)
  {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < Tiny ? Tiny : d;
    c = b + an / c;
    c = std::abs(c) < Tiny ? Tiny : c;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < Epsilon)
    {
      break;
    }
  }
  return std::min(1.0, front * h);
}

/// The continued fraction of the incomplete beta function (modified Lentz).
double BetaFraction(double a, double b, double x)
{
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  d = 1.0 / (std::abs(d) < Tiny ? Tiny : d);
  double h = d;
  for (int m = 1; m < MaxTerms; ++m)
  {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    d = 1.0 / (std::abs(d) < Tiny ? Tiny : d);
    c = 1.0 + aa / c;
    c = std::abs(c) < Tiny ? Tiny : c;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    d = 1.0 / (std::abs(d) < Tiny ? Tiny : d);
    c = 1.0 + aa / c;
    c = std::abs(c) < Tiny ? Tiny : c;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < Epsilon)
    {
      break;
    }
  }
  return h;
}

/// Regularised incomplete beta function I_x(a, b).
double RegularizedBeta(double x, double a, double b)
{
  if (!(x > 0))
  {
    return 0.0;
  }
  if (!(x < 1))
  {
    return 1.0;
  }
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  return x < (a + 1.0) / (a + b + 2.0) ? front * BetaFraction(a, b, x) / a
                                       : 1.0 - front * BetaFraction(b, a, 1.0 - x) / b;
}

std::string Number(double v)
{
  std::ostringstream s;
  if (v != 0 && std::abs(v) < 1e-3)
  {
    s.setf(std::ios::scientific);
    s.precision(1);
  }
  else
  {
    s.setf(std::ios::fixed);
    s.precision(3);
  }
  s << v;
  return s.str();
}
} // namespace

double ChiSquareSurvival(double x, double dof)
{
  return UpperGammaQ(0.5 * dof, 0.5 * x);
}

double FSurvival(double f, double d1, double d2)
{
  if (!(f > 0))
  {
    return 1.0;
  }
  return RegularizedBeta(d2 / (d2 + d1 * f), 0.5 * d2, 0.5 * d1);
}

ModelChoice ChooseCameraModel(const std::vector<ModelCost>& candidates, double observations,
                              double pixelNoise, double falseAlarmRate,
                              double metadataFalseAlarmRate)
{
  // Least model first; the largest valid one estimates the noise when it is not given.
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i)
  {
    if (candidates[i].Valid)
    {
      order.push_back(i);
    }
  }
  ModelChoice choice;
  if (order.empty())
  {
    choice.Reason = "no model could be fitted";
    return choice;
  }
  std::sort(
    order.begin(), order.end(),
    [&](int a, int b)
    { return CameraModelDegrees(candidates[a].Model) < CameraModelDegrees(candidates[b].Model); });
  const ModelCost& largest = candidates[order.back()];
  const double residualDof = observations - CameraModelDegrees(largest.Model);
  const bool given = pixelNoise > 0;
  const double sigma2 = given ? pixelNoise * pixelNoise : largest.Cost / std::max(1.0, residualDof);

  std::ostringstream tests;
  for (std::size_t c = 0; c < order.size(); ++c)
  {
    const ModelCost& small = candidates[order[c]];
    const double level =
      small.Model == CameraModel::KnownIntrinsics ? metadataFalseAlarmRate : falseAlarmRate;
    bool rejected = false;
    for (std::size_t l = c + 1; l < order.size() && !rejected; ++l)
    {
      const ModelCost& large = candidates[order[l]];
      const double added = CameraModelDegrees(large.Model) - CameraModelDegrees(small.Model);
      const double drop = std::max(0.0, small.Cost - large.Cost);
      double p = 1.0;
      std::ostringstream test;
      if (given || !(residualDof > 0))
      {
        const double statistic = drop / std::max(sigma2, Tiny);
        p = ChiSquareSurvival(statistic, added);
        test << "chi-square " << Number(statistic) << " on " << added << " degrees of freedom";
      }
      else
      {
        const double statistic = (drop / added) / std::max(sigma2, Tiny);
        p = FSurvival(statistic, added, residualDof);
        test << "F " << Number(statistic) << " on (" << added << ", " << residualDof
             << ") degrees of freedom";
      }
      rejected = p < level;
      tests << (tests.tellp() > 0 ? "; " : "") << CameraModelName(large.Model) << " against "
            << CameraModelName(small.Model) << ": " << test.str() << ", p = " << Number(p)
            << (rejected ? " < " : " >= ") << Number(level);
    }
    if (!rejected || c + 1 == order.size())
    {
      choice.Index = order[c];
      break;
    }
  }
  const std::string chosen = CameraModelName(candidates[choice.Index].Model);
  std::ostringstream why;
  why << chosen << " is the least model that no larger model beats at the false-alarm rate "
      << Number(falseAlarmRate)
      << (order.size() > 2 ? " (metadata " + Number(metadataFalseAlarmRate) + ")" : "")
      << " (sigma " << Number(std::sqrt(sigma2)) << " px, "
      << (given ? "given"
                : "estimated from the " + std::string(CameraModelName(largest.Model)) + " fit")
      << "): " << tests.str();
  choice.Reason = why.str();
  return choice;
}
} // namespace af
