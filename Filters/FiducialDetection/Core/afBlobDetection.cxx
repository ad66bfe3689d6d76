#include "afBlobDetection.h"

#include "afImageFilters.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace af
{
namespace
{
/// Width (px) of the ring around a blob's window that the background is fitted to.
constexpr double RingWidth = 3.0;
/// Directions tried for the background's profile (over 180 degrees).
constexpr int ProfileDirections = 24;
/// Width of the centroid's Gaussian weight, in blob radii.
constexpr double CentroidWeightWidth = 0.8;
/// Weight of the profile's second differences against one pixel of the ring.
constexpr double ProfileSmoothing = 1e-3;

float Pixel(const ImageView& image, int u, int v)
{
  return image.Data[static_cast<std::size_t>(v) * image.Width + u];
}

struct Maximum
{
  double Response;
  int U, V;
  double Radius;
};

/// Local maxima of `response` over a (2 n + 1)^2 neighbourhood, strongest first.
std::vector<Maximum> LocalMaxima(const std::vector<double>& response, const std::vector<int>& scale,
                                 const std::vector<double>& radii, int w, int h, int n)
{
  std::vector<Maximum> maxima;
  for (int v = 0; v < h; ++v)
  {
    for (int u = 0; u < w; ++u)
    {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double r = response[i];
      if (!(r > 0))
      {
        continue;
      }
      bool isMaximum = true;
      for (int dv = -n; dv <= n && isMaximum; ++dv)
      {
        for (int du = -n; du <= n; ++du)
        {
          const int uu = u + du, vv = v + dv;
          if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= w || vv >= h)
          {
            continue;
          }
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          // Ties go to the first pixel in storage order.
          if (response[j] > r || (response[j] == r && j < i))
          {
            isMaximum = false;
            break;
          }
        }
      }
      if (isMaximum)
      {
        maxima.push_back({ r, u, v, radii[scale[i]] });
      }
    }
  }
  std::sort(maxima.begin(), maxima.end(),
            [](const Maximum& a, const Maximum& b) { return a.Response > b.Response; });
  return maxima;
}

/// Piecewise-linear ("hat") basis on integer knots -half..half: the two knots around t and weights.
void Hat(double t, int half, int& k, double& f)
{
  const double x = std::clamp(t + half, 0.0, 2.0 * half - 1e-9);
  k = static_cast<int>(std::floor(x));
  f = x - k;
}

/// The pixels MeasureBlob looks at around a centre, and the background model's size.
struct WindowGeometry
{
  double Window; ///< blob pixels: distance <= Window + 0.5
  double Outer;  ///< background ring: Window + 0.5 .. Outer
  int Reach;     ///< pixels sampled on each side of the centre
  int Half;      ///< the profile's knots: -Half..Half
  int Knots;
  int Unknowns; ///< the profile's knots and the slope
};

WindowGeometry GeometryOfWindow(double radius)
{
  WindowGeometry g;
  g.Window = radius + 2.0;
  g.Outer = g.Window + 0.5 + RingWidth;
  g.Reach = static_cast<int>(std::ceil(g.Outer)) + 1;
  g.Half = static_cast<int>(std::ceil(g.Outer));
  g.Knots = 2 * g.Half + 1;
  g.Unknowns = g.Knots + 1;
  return g;
}

struct Sample
{
  double Du, Dv, Value;
  int U, V;
  bool Ring, Inside;
};

/// The pixels within the window's outer edge around `centre`; false when the window leaves the
/// image or the ring holds too few pixels to fit the background.
bool SampleWindow(const ImageView& image, const WindowGeometry& g, const Vec2& centre,
                  std::vector<Sample>& samples, int& ringCount)
{
  const int w = image.Width, h = image.Height;
  // The window must lie inside the image, or the centroid is biased.
  if (centre.x() < g.Window + 0.5 || centre.y() < g.Window + 0.5 ||
      centre.x() > w - 1 - g.Window - 0.5 || centre.y() > h - 1 - g.Window - 0.5)
  {
    return false;
  }
  const int ui = static_cast<int>(std::lround(centre.x()));
  const int vi = static_cast<int>(std::lround(centre.y()));
  samples.clear();
  ringCount = 0;
  for (int v = std::max(0, vi - g.Reach); v <= std::min(h - 1, vi + g.Reach); ++v)
  {
    for (int u = std::max(0, ui - g.Reach); u <= std::min(w - 1, ui + g.Reach); ++u)
    {
      const double du = u - centre.x(), dv = v - centre.y();
      const double d = std::hypot(du, dv);
      if (d > g.Outer)
      {
        continue;
      }
      const bool ring = d > g.Window + 0.5;
      samples.push_back({ du, dv, static_cast<double>(Pixel(image, u, v)), u, v, ring, !ring });
      ringCount += ring ? 1 : 0;
    }
  }
  return ringCount >= 12;
}

struct RingRow
{
  int Knot;
  double Fraction, Along, Value;
};

/// Each ring sample's row of the model: the profile's hat at its distance across the direction,
/// and the slope along it.
void RingRows(const std::vector<Sample>& samples, const WindowGeometry& g, int direction,
              std::vector<RingRow>& rows)
{
  const double angle = Pi * direction / ProfileDirections;
  const double cu = std::cos(angle), cv = std::sin(angle);
  rows.clear();
  for (const Sample& s : samples)
  {
    if (s.Ring)
    {
      RingRow r;
      Hat(s.Du * cu + s.Dv * cv, g.Half, r.Knot, r.Fraction);
      r.Along = -s.Du * cv + s.Dv * cu;
      r.Value = s.Value;
      rows.push_back(r);
    }
  }
}

/// Least squares of the profile and the slope on the ring's rows, the profile's second
/// differences damped.
Eigen::VectorXd SolveProfile(const std::vector<RingRow>& rows, const WindowGeometry& g)
{
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(g.Unknowns, g.Unknowns);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(g.Unknowns);
  for (const RingRow& r : rows)
  {
    const int index[3] = { r.Knot, r.Knot + 1, g.Knots };
    const double value[3] = { 1.0 - r.Fraction, r.Fraction, r.Along };
    for (int i = 0; i < 3; ++i)
    {
      rhs[index[i]] += value[i] * r.Value;
      for (int j = 0; j < 3; ++j)
      {
        normal(index[i], index[j]) += value[i] * value[j];
      }
    }
  }
  for (int k = 0; k + 2 < g.Knots; ++k)
  {
    const int index[3] = { k, k + 1, k + 2 };
    const double value[3] = { 1.0, -2.0, 1.0 };
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        normal(index[i], index[j]) += ProfileSmoothing * value[i] * value[j];
      }
    }
  }
  normal.diagonal().array() += 1e-12;
  return normal.ldlt().solve(rhs);
}

/// Sum of the squared residuals of the ring's rows under the coefficients `c`.
double ProfileMisfit(const std::vector<RingRow>& rows, const Eigen::VectorXd& c,
                     const WindowGeometry& g)
{
  double misfit = 0.0;
  for (const RingRow& r : rows)
  {
    const double model =
      (1.0 - r.Fraction) * c[r.Knot] + r.Fraction * c[r.Knot + 1] + r.Along * c[g.Knots];
    misfit += (r.Value - model) * (r.Value - model);
  }
  return misfit;
}

/// The background fitted to the ring: the best direction's profile and slope.
struct BackgroundFit
{
  int Direction = 0;
  double Misfit = 0.0;
  Eigen::VectorXd Coefficients;
};

/// Fit the background on the ring: a profile across one direction plus a slope along it, in the
/// direction that fits best. False when no direction gives a finite misfit.
bool FitBackground(const std::vector<Sample>& samples, const WindowGeometry& g, int iteration,
                   BackgroundFit& fit)
{
  fit.Misfit = std::numeric_limits<double>::infinity();
  std::vector<RingRow> rows;
  // All directions first; later iterations (the centre moves little) look around the best.
  const int previous = fit.Direction;
  for (int step = 0; step < (iteration == 0 ? ProfileDirections : 3); ++step)
  {
    const int a =
      iteration == 0 ? step : (previous + step - 1 + ProfileDirections) % ProfileDirections;
    RingRows(samples, g, a, rows);
    const Eigen::VectorXd c = SolveProfile(rows, g);
    const double misfit = ProfileMisfit(rows, c, g);
    if (misfit < fit.Misfit)
    {
      fit.Misfit = misfit;
      fit.Coefficients = c;
      fit.Direction = a;
    }
  }
  return std::isfinite(fit.Misfit);
}

/// The fitted background at every sample, and the centroid of the background-subtracted
/// intensity in `next`; false when the blob has no excess over the background.
bool Centroid(const std::vector<Sample>& samples, const WindowGeometry& g, const BackgroundFit& fit,
              double radius, double sign, std::vector<double>& background, Vec2& next)
{
  // Centroid of the background-subtracted intensity, weighted by a Gaussian of 0.8 radius within
  // a one-pixel soft edge: symmetric about the centre, so the fixed point stays unbiased for a
  // round blob while the noise of the outer pixels counts less (27 % less error on the phantom).
  const double bestAngle = Pi * fit.Direction / ProfileDirections;
  const double cu = std::cos(bestAngle), cv = std::sin(bestAngle);
  background.assign(samples.size(), 0.0);
  double sum = 0.0;
  Vec2 moment = Vec2::Zero();
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    const Sample& s = samples[i];
    int k;
    double f;
    Hat(s.Du * cu + s.Dv * cv, g.Half, k, f);
    background[i] = (1.0 - f) * fit.Coefficients[k] + f * fit.Coefficients[k + 1] +
      (-s.Du * cv + s.Dv * cu) * fit.Coefficients[g.Knots];
    if (!s.Inside)
    {
      continue;
    }
    const double d = std::hypot(s.Du, s.Dv);
    const double weight = std::clamp(g.Window + 0.5 - d, 0.0, 1.0) *
      std::exp(-0.5 * d * d / (CentroidWeightWidth * CentroidWeightWidth * radius * radius));
    const double excess = sign * (s.Value - background[i]) * weight;
    sum += excess;
    moment += excess * Vec2(s.U, s.V);
  }
  if (!(sum > 0))
  {
    return false;
  }
  next = moment / sum;
  return true;
}

/// The blob's mean contrast over its central pixels and the eigenvalues of its second moments.
struct BlobShape
{
  double Contrast = 0.0;
  double Small = 0.0, Large = 0.0;
};

/// Contrast, shape and size around the final centre (samples of the last window).
bool MeasureShape(const std::vector<Sample>& samples, const std::vector<double>& background,
                  const WindowGeometry& g, const Vec2& centre, double sign, BlobShape& shape)
{
  double peak = 0.0, sum = 0.0;
  int peakCount = 0;
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    const Sample& s = samples[i];
    if (!s.Inside)
    {
      continue;
    }
    const Vec2 d(s.U - centre.x(), s.V - centre.y());
    const double excess = sign * (s.Value - background[i]);
    if (d.norm() <= 1.0)
    {
      peak += excess;
      ++peakCount;
    }
    const double weight = std::clamp(g.Window + 0.5 - d.norm(), 0.0, 1.0);
    const double positive = std::max(0.0, excess) * weight;
    sum += positive;
    second += positive * d * d.transpose();
  }
  if (!(sum > 0) || peakCount == 0)
  {
    return false;
  }
  second /= sum;
  const double mean = 0.5 * (second(0, 0) + second(1, 1));
  const double spread = std::hypot(0.5 * (second(0, 0) - second(1, 1)), second(0, 1));
  shape.Contrast = peak / peakCount;
  shape.Small = std::max(0.0, mean - spread);
  shape.Large = std::max(1e-12, mean + spread);
  return true;
}

/// The blob's measures from its shape and the noise of its surroundings.
void DescribeBlob(const Vec2& centre, const BlobShape& shape, double noiseSigma, double ringMisfit,
                  Blob& blob)
{
  blob.Position = centre;
  blob.Contrast = shape.Contrast;
  blob.Noise = std::max(noiseSigma, ringMisfit);
  blob.ContrastToNoise =
    blob.Noise > 0 ? blob.Contrast / blob.Noise : std::numeric_limits<double>::infinity();
  blob.Roundness = shape.Small / shape.Large;
  // A sphere's projection sqrt(1 - rho^2 / r^2) has variance r^2 / 5 per axis; a pixel adds 1/12.
  blob.Diameter =
    2.0 * std::sqrt(std::max(0.0, 0.5 * (shape.Small + shape.Large) - 1.0 / 12.0) / 0.2);
  blob.Confidence = blob.Roundness * (1.0 - std::exp(-std::max(0.0, blob.ContrastToNoise) / 10.0));
}

/// What is wrong with the parameters or the image's size, or "".
std::string CheckDetectionInput(const ImageView& image, const BlobDetectionParams& p)
{
  std::ostringstream msg;
  if (!(p.MinimumDiameter > 0) || !(p.MaximumDiameter >= p.MinimumDiameter) ||
      !std::isfinite(p.MaximumDiameter))
  {
    msg << "the expected blob diameters must satisfy 0 < minimum <= maximum, got "
        << p.MinimumDiameter << " .. " << p.MaximumDiameter << " px";
  }
  else if (p.MaximumDiameter > 200)
  {
    msg << "the expected blob diameter " << p.MaximumDiameter
        << " px is implausibly large; check the pixel spacing and the magnification range";
  }
  else if (p.ScaleCount < 1 || p.MaximumBlobs < 1)
  {
    msg << "ScaleCount and MaximumBlobs must be at least 1";
  }
  else if (!(p.MinimumContrastToNoise >= 0) ||
           !(p.MinimumRoundness >= 0 && p.MinimumRoundness <= 1))
  {
    msg << "the minimum contrast-to-noise must be >= 0 and the minimum roundness in 0..1";
  }
  else if (!image.Data || image.Width < 1 || image.Height < 1)
  {
    msg << "the image is empty";
  }
  else if (std::min(image.Width, image.Height) < 2 * (p.MaximumDiameter / 2 + 2 + RingWidth) + 3)
  {
    msg << "the image (" << image.Width << " x " << image.Height
        << " px) is smaller than one blob window for " << p.MaximumDiameter << " px blobs";
  }
  return msg.str();
}

/// The image's pixels as doubles; false, with `error` naming the first, when one is not finite.
bool FinitePixels(const ImageView& image, std::vector<double>& pixels, std::string& error)
{
  const int w = image.Width;
  const std::size_t count = static_cast<std::size_t>(w) * image.Height;
  pixels.resize(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    pixels[i] = image.Data[i];
    if (!std::isfinite(pixels[i]))
    {
      std::ostringstream msg;
      msg << "the image holds a non-finite value at pixel (" << i % w << ", " << i / w
          << "); replace NaN and infinite pixels first";
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// The blob radii of the scales, geometrically spaced from the smallest to the largest expected.
std::vector<double> ScaleRadii(const BlobDetectionParams& p)
{
  const int scales = p.MaximumDiameter > p.MinimumDiameter ? std::max(2, p.ScaleCount) : 1;
  std::vector<double> radii(scales);
  for (int s = 0; s < scales; ++s)
  {
    const double t = scales > 1 ? static_cast<double>(s) / (scales - 1) : 0.0;
    radii[s] = 0.5 * p.MinimumDiameter * std::pow(p.MaximumDiameter / p.MinimumDiameter, t);
  }
  return radii;
}

/// The strongest response of each pixel over the scales, for bright and for dark blobs, and the
/// scale that gave it.
struct ScaleResponses
{
  std::vector<double> Bright, Dark;
  std::vector<int> BrightScale, DarkScale;
};

/// The scale-normalised Laplacian of Gaussian (sigma = r / sqrt(2)) at every radius, its maximum
/// over the scales for either polarity.
ScaleResponses LaplacianResponses(const std::vector<double>& pixels, int w, int h,
                                  const std::vector<double>& radii)
{
  const std::size_t count = static_cast<std::size_t>(w) * h;
  ScaleResponses r;
  r.Bright.assign(count, -std::numeric_limits<double>::infinity());
  r.Dark = r.Bright;
  r.BrightScale.assign(count, 0);
  r.DarkScale.assign(count, 0);
  std::vector<double> g, g2, a, b, xx, yy;
  for (int s = 0; s < static_cast<int>(radii.size()); ++s)
  {
    const double sigma = radii[s] / std::sqrt(2.0);
    GaussianKernels(sigma, g, g2);
    Convolve(pixels, w, h, g2, 0, a);
    Convolve(a, w, h, g, 1, xx);
    Convolve(pixels, w, h, g, 0, b);
    Convolve(b, w, h, g2, 1, yy);
    for (std::size_t i = 0; i < count; ++i)
    {
      const double response = -sigma * sigma * (xx[i] + yy[i]);
      if (response > r.Bright[i])
      {
        r.Bright[i] = response;
        r.BrightScale[i] = s;
      }
      if (-response > r.Dark[i])
      {
        r.Dark[i] = -response;
        r.DarkScale[i] = s;
      }
    }
  }
  return r;
}

/// The local maxima of the requested polarity, strongest first, and in `polarity` the one used
/// (for Automatic, the one whose k-th strongest maximum responds more).
std::vector<Maximum> MaximaOfPolarity(const ScaleResponses& r, const std::vector<double>& radii,
                                      int w, int h, const BlobDetectionParams& p,
                                      BlobPolarity& polarity)
{
  const int neighbourhood = std::max(1, static_cast<int>(std::floor(radii.front())));
  std::vector<Maximum> maxima;
  if (p.Polarity == BlobPolarity::Dark)
  {
    maxima = LocalMaxima(r.Dark, r.DarkScale, radii, w, h, neighbourhood);
    polarity = BlobPolarity::Dark;
  }
  else
  {
    maxima = LocalMaxima(r.Bright, r.BrightScale, radii, w, h, neighbourhood);
    polarity = BlobPolarity::Bright;
    if (p.Polarity == BlobPolarity::Automatic)
    {
      // Markers are the most compact strong objects: their polarity's k-th maximum is stronger.
      std::vector<Maximum> other = LocalMaxima(r.Dark, r.DarkScale, radii, w, h, neighbourhood);
      const std::size_t k = static_cast<std::size_t>(std::clamp(p.ExpectedBlobs, 1, 6));
      const double brightK = maxima.size() >= k ? maxima[k - 1].Response : 0.0;
      const double darkK = other.size() >= k ? other[k - 1].Response : 0.0;
      if (darkK > brightK)
      {
        maxima.swap(other);
        polarity = BlobPolarity::Dark;
      }
    }
  }
  return maxima;
}

/// Measure the strongest maxima (at most 4 MaximumBlobs of them, counted in result.Maxima) and
/// keep in result.Blobs those round and contrasted enough and not already found.
void KeepBlobs(const ImageView& image, const std::vector<Maximum>& maxima,
               const BlobDetectionParams& p, double sign, BlobDetectionResult& result)
{
  const std::size_t examine =
    std::min(maxima.size(), static_cast<std::size_t>(4) * static_cast<std::size_t>(p.MaximumBlobs));
  for (std::size_t m = 0; m < examine && static_cast<int>(result.Blobs.size()) < p.MaximumBlobs;
       ++m)
  {
    ++result.Maxima;
    Blob blob;
    if (!MeasureBlob(image, Vec2(maxima[m].U, maxima[m].V), maxima[m].Radius, sign,
                     result.NoiseSigma, blob))
    {
      continue;
    }
    blob.Response = maxima[m].Response;
    if (blob.ContrastToNoise < p.MinimumContrastToNoise || blob.Roundness < p.MinimumRoundness)
    {
      continue;
    }
    const bool duplicate = std::any_of(
      result.Blobs.begin(), result.Blobs.end(),
      [&](const Blob& o) { return (o.Position - blob.Position).norm() < maxima[m].Radius; });
    if (!duplicate)
    {
      result.Blobs.push_back(blob);
    }
  }
}
} // namespace

double EstimateImageNoise(const ImageView& image)
{
  const int w = image.Width, h = image.Height;
  if (w < 3 || h < 3)
  {
    return 0.0;
  }
  std::vector<double> highPass;
  highPass.reserve(static_cast<std::size_t>(w - 2) * (h - 2));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int v = 1; v < h - 1; ++v)
  {
    for (int u = 1; u < w - 1; ++u)
    {
      const double c = Pixel(image, u, v);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
      highPass.push_back(c -
                         0.25 *
                           (Pixel(image, u - 1, v) + Pixel(image, u + 1, v) +
                            Pixel(image, u, v - 1) + Pixel(image, u, v + 1)));
    }
  }
  const auto median = [](std::vector<double>& x)
  {
    const auto mid = x.begin() + x.size() / 2;
    std::nth_element(x.begin(), mid, x.end());
    return *mid;
  };
  const double m = median(highPass);
  for (double& x : highPass)
  {
    x = std::abs(x - m);
  }
  const double sigma = 1.4826 * median(highPass) / std::sqrt(1.25);
  // A noise-free image has no noise to measure: keep a floor relative to its range.
  return std::max(sigma, 1e-6 * std::max(hi - lo, 1e-300));
}

bool MeasureBlob(const ImageView& image, const Vec2& start, double radius, double sign,
                 double noiseSigma, Blob& blob)
{
  const WindowGeometry g = GeometryOfWindow(radius);
  std::vector<Sample> samples;
  std::vector<double> background;
  BackgroundFit fit;
  Vec2 centre = start;
  double ringMisfit = 0.0;
  // Move the centre to the centroid above the local background until it stays put.
  for (int iteration = 0; iteration < 8; ++iteration)
  {
    int ringCount = 0;
    if (!SampleWindow(image, g, centre, samples, ringCount) ||
        !FitBackground(samples, g, iteration, fit))
    {
      return false;
    }
    ringMisfit = std::sqrt(fit.Misfit / ringCount);
    Vec2 next;
    if (!Centroid(samples, g, fit, radius, sign, background, next))
    {
      return false;
    }
    if (!next.allFinite() || (next - start).norm() > radius + 1.0)
    {
      return false;
    }
    const double moved = (next - centre).norm();
    centre = next;
    if (moved < 1e-3)
    {
      break;
    }
  }

  BlobShape shape;
  if (!MeasureShape(samples, background, g, centre, sign, shape))
  {
    return false;
  }
  DescribeBlob(centre, shape, noiseSigma, ringMisfit, blob);
  return true;
}

bool DetectBlobs(const ImageView& image, const BlobDetectionParams& p, BlobDetectionResult& result,
                 std::string& error)
{
  result = BlobDetectionResult();
  const std::string problem = CheckDetectionInput(image, p);
  if (!problem.empty())
  {
    error = problem;
    return false;
  }
  std::vector<double> pixels;
  if (!FinitePixels(image, pixels, error))
  {
    return false;
  }
  result.NoiseSigma = EstimateImageNoise(image);

  // Scale-normalised Laplacian of Gaussian at each expected radius.
  const std::vector<double> radii = ScaleRadii(p);
  const ScaleResponses responses = LaplacianResponses(pixels, image.Width, image.Height, radii);
  const std::vector<Maximum> maxima =
    MaximaOfPolarity(responses, radii, image.Width, image.Height, p, result.Polarity);
  const double sign = result.Polarity == BlobPolarity::Dark ? -1.0 : 1.0;

  // Measure the strongest maxima; keep round, contrasted, distinct blobs.
  KeepBlobs(image, maxima, p, sign, result);
  return true;
}
} // namespace af
