#include "afOverCompositing.h"

#include "afPlainCompositing.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace af
{
namespace
{
/// The pixel-independent parts of the geometry: M^-1, M^T, the source, the depths.
struct RayGeometry
{
  Mat3 Minv, Mt;
  Vec3 Source;
  double DepthStep;
  std::vector<double> Depths;

  explicit RayGeometry(const PyramidGeometry& pyramid)
  {
    const Mat3 M = pyramid.P.leftCols<3>();
    this->Minv = M.inverse();
    this->Mt = M.transpose();
    this->Source = -this->Minv * pyramid.P.col(3);
    this->DepthStep = pyramid.DepthStep();
    this->Depths.resize(pyramid.Slices);
    for (int k = 0; k < pyramid.Slices; ++k)
    {
      this->Depths[k] = pyramid.Depth(k);
    }
  }
};

/// Extinction of an opaque table entry (opacity 1): exp(-50) is below any transmittance that
/// matters.
constexpr double MaximumExtinction = 50.0;

/// Sample of the pyramid with the index clamped to its extent.
inline float At(const float* samples, int w, int h, int n, int i, int j, int k)
{
  i = std::clamp(i, 0, w - 1);
  j = std::clamp(j, 0, h - 1);
  k = std::clamp(k, 0, n - 1);
  return samples[(static_cast<std::size_t>(k) * h + j) * w + i];
}

/// Gradient in frame mm at pyramid index (ii, jj, k) (ii, jj from the pyramid's corner).
Vec3 Gradient(const float* samples, const PyramidGeometry& pyramid, const RayGeometry& ray, int ii,
              int jj, int k)
{
  const int w = pyramid.Width(), h = pyramid.Height(), n = pyramid.Slices;
  const double gi = 0.5 * (At(samples, w, h, n, ii + 1, jj, k) - At(samples, w, h, n, ii - 1, jj, k));
  const double gj = 0.5 * (At(samples, w, h, n, ii, jj + 1, k) - At(samples, w, h, n, ii, jj - 1, k));
  const double gk = 0.5 * (At(samples, w, h, n, ii, jj, k + 1) - At(samples, w, h, n, ii, jj, k - 1));
  const double z = ray.Depths[k];
  const double u = pyramid.I0 + ii, v = pyramid.J0 + jj;
  const Vec3 local(gi / z, gj / z, -(u * gi + v * gj) / z - gk / ray.DepthStep);
  return ray.Mt * local;
}

/// The common case (one variable, colour or opacity, nothing weighing the samples): single-
/// precision accumulators and the vector kernel of afPlainCompositing.
void PlainRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
               const CompositeTables& tables, int rowBegin, int rowEnd, float* image)
{
  const RayGeometry ray(pyramid);
  const int w = pyramid.Width(), h = pyramid.Height(), n = pyramid.Slices;
  const TransferTable& transfer = p.Table;
  PlainTable table;
  table.Packed = tables.Packed.data();
  table.Entries = transfer.Entries();
  table.Lowest = static_cast<float>(transfer.Minimum);
  table.ToIndex = static_cast<float>((table.Entries - 1) / (transfer.Maximum - transfer.Minimum));
  table.Colour = p.Mode != CompositeMode::OpacityOnly;
  float zeroBelow = 0.0f, zeroFrom = 0.0f;
  TransparentEnds(table, zeroBelow, zeroFrom);
  const float termination = static_cast<float>(p.TerminationTransmittance);
  std::vector<float> exponent(w), accumulators(5 * static_cast<std::size_t>(w));
  PlainState state;
  state.T = accumulators.data();
  state.R = state.T + w;
  state.G = state.R + w;
  state.B = state.G + w;
  state.A = state.B + w;
  for (int jj = rowBegin; jj < rowEnd; ++jj)
  {
    const double v = pyramid.J0 + jj;
    for (int ii = 0; ii < w; ++ii)
    {
      const Vec3 direction = ray.Minv * Vec3(pyramid.I0 + ii, v, 1.0);
      exponent[ii] = static_cast<float>(ray.DepthStep * direction.norm() / transfer.UnitDistance);
    }
    std::fill(state.T, state.T + w, 1.0f);
    std::fill(state.R, state.R + 4 * static_cast<std::size_t>(w), 0.0f);
    int active = w;
    // Front to back: k = n - 1 is the nearest slice.
    for (int k = n - 1; k >= 0 && active > 0; --k)
    {
      const float* row = samples + (static_cast<std::size_t>(k) * h + jj) * w;
      active -= CompositePlainRow(row, w, table, zeroBelow, zeroFrom, exponent.data(), termination, state);
    }
    float* out = image + static_cast<std::size_t>(jj) * w * 4;
    for (int ii = 0; ii < w; ++ii)
    {
      const bool grey = !table.Colour;
      out[4 * ii] = grey ? state.A[ii] : state.R[ii];
      out[4 * ii + 1] = grey ? state.A[ii] : state.G[ii];
      out[4 * ii + 2] = grey ? state.A[ii] : state.B[ii];
      out[4 * ii + 3] = state.A[ii];
    }
  }
}

} // namespace

const char* CompositeModeName(CompositeMode mode)
{
  switch (mode)
  {
    case CompositeMode::Additive:
      return "Additive";
    case CompositeMode::OpacityOnly:
      return "Opacity Only";
    case CompositeMode::ColourOpacity:
      return "Colour Opacity";
    case CompositeMode::Gradient:
      return "Gradient";
    case CompositeMode::Shaded:
      return "Shaded";
  }
  return "Unknown";
}

int CompositeComponents(CompositeMode mode)
{
  return mode == CompositeMode::Additive ? 1 : 4;
}

std::string CheckComposite(const CompositeParams& p)
{
  const int mode = static_cast<int>(p.Mode);
  if (mode < 0 || mode > 4)
  {
    return "the mode must be Additive, Opacity Only, Colour Opacity, Gradient or Shaded";
  }
  if (!std::isfinite(p.AdditiveOffset))
  {
    return "AdditiveOffset must be finite";
  }
  if (p.SourceGradient)
  {
    const GridGeometry& g = p.SourceGrid;
    const bool sized = g.Dimensions[0] > 0 && g.Dimensions[1] > 0 && g.Dimensions[2] > 0;
    const bool spaced = (g.Spacing.array() > 0.0).all() && g.Spacing.allFinite() && g.Origin.allFinite();
    if (!sized || !spaced || !g.Direction.allFinite() || std::abs(g.Direction.determinant()) < 1e-6)
    {
      return "the source volume's grid must have voxels, finite positive spacing, a finite origin and "
             "an invertible direction";
    }
  }
  if (p.Mode == CompositeMode::Additive)
  {
    const GridGeometry& g = p.AdditiveVolume;
    if ((g.Dimensions[0] != 0 || g.Dimensions[1] != 0 || g.Dimensions[2] != 0) &&
        !CheckGrid(g, "the volume of the radiograph").empty())
    {
      return CheckGrid(g, "the volume of the radiograph");
    }
    return "";
  }
  const TransferTable& t = p.Table;
  if (p.Second)
  {
    const TransferTable2& t2 = p.Table2;
    const std::size_t count = static_cast<std::size_t>(std::max(0, t2.Entries)) * std::max(0, t2.Entries);
    if (t2.Entries < 2 || t2.Opacity.size() != count || t2.Colour.size() != 3 * count)
    {
      return "the two-variable table needs two or more entries a side of colour and opacity";
    }
    for (int a = 0; a < 2; ++a)
    {
      if (!std::isfinite(t2.Minimum[a]) || !std::isfinite(t2.Maximum[a]) || !(t2.Maximum[a] > t2.Minimum[a]))
      {
        return "the two-variable table's ranges must be finite and not empty";
      }
    }
    if (p.Preintegrated)
    {
      return "pre-integration classifies one variable; turn Preintegrated off for two";
    }
  }
  else if (t.Entries() < 2 || t.Colour.size() != 3 * t.Opacity.size())
  {
    return "the transfer function table needs two or more entries of colour and opacity";
  }
  else if (!std::isfinite(t.Minimum) || !std::isfinite(t.Maximum) || !(t.Maximum > t.Minimum))
  {
    return "the transfer function's scalar range must be finite and not empty";
  }
  if (!(t.UnitDistance > 0) || !std::isfinite(t.UnitDistance))
  {
    return "the opacity unit distance must be a positive number of mm";
  }
  for (float a : p.Second ? p.Table2.Opacity : t.Opacity)
  {
    if (!(a >= 0.0f && a <= 1.0f))
    {
      return "opacities must lie between 0 and 1";
    }
  }
  if (!(p.GradientScale >= 0) || !std::isfinite(p.GradientScale) || !(p.Ambient >= 0) ||
      !(p.Diffuse >= 0) || !(p.Specular >= 0) || !(p.SpecularPower >= 0) ||
      !std::isfinite(p.Ambient + p.Diffuse + p.Specular + p.SpecularPower))
  {
    return "GradientScale, Ambient, Diffuse, Specular and SpecularPower must be finite and not "
           "negative";
  }
  if (p.Mode == CompositeMode::Shaded && p.Lights.empty())
  {
    return "Shaded needs at least one light";
  }
  for (const CompositeLight& l : p.Lights)
  {
    if ((!l.AtViewer && !(l.Direction.norm() > 0)) || !l.Direction.allFinite() ||
        !std::isfinite(l.Intensity))
    {
      return "a light needs a finite, non-zero direction and a finite intensity";
    }
  }
  for (const Matte& m : p.Mattes)
  {
    if (!m.Centre.allFinite() || !m.HalfSize.allFinite() || !m.Normal.allFinite() ||
        !(m.Feather >= 0) || !std::isfinite(m.Radius + m.Feather + m.Strength) ||
        (m.Kind == Matte::Plane && !(m.Normal.norm() > 0)) ||
        (m.Kind == Matte::Sphere && !(m.Radius > 0)) ||
        (m.Kind == Matte::Box && (!(m.HalfSize.minCoeff() > 0) || !m.Axes.allFinite() ||
                                  !(m.Axes * m.Axes.transpose()).isIdentity(1e-9))))
    {
      return "a matte has a non-finite or empty shape (plane normal, sphere radius, box size) or "
             "a negative feather";
    }
  }
  return "";
}

Vec3 PyramidGradient(const float* samples, const PyramidGeometry& pyramid, int ii, int jj, int k)
{
  return Gradient(samples, pyramid, RayGeometry(pyramid), ii, jj, k);
}

double LargestGradient(const float* samples, const PyramidGeometry& pyramid)
{
  const RayGeometry ray(pyramid);
  std::vector<double> magnitudes;
  for (int k = 1; k + 1 < pyramid.Slices; k += 3)
  {
    for (int jj = 1; jj + 1 < pyramid.Height(); jj += 4)
    {
      for (int ii = 1; ii + 1 < pyramid.Width(); ii += 4)
      {
        magnitudes.push_back(Gradient(samples, pyramid, ray, ii, jj, k).norm());
      }
    }
  }
  if (magnitudes.empty())
  {
    return 0.0;
  }
  // The 99.5th percentile: robust to a few metal edges.
  const auto at = magnitudes.begin() + static_cast<std::ptrdiff_t>(0.995 * (magnitudes.size() - 1));
  std::nth_element(magnitudes.begin(), at, magnitudes.end());
  return *at;
}

CompositeTables PrepareComposite(const CompositeParams& p)
{
  CompositeTables tables;
  if (p.Mode == CompositeMode::Additive)
  {
    return tables;
  }
  const auto extinctionOf = [](float opacity)
  { return opacity >= 1.0f ? MaximumExtinction : -std::log1p(-static_cast<double>(opacity)); };
  if (p.Second)
  {
    // Two variables: the extinction of each entry of the two-variable table.
    tables.Extinction2.resize(p.Table2.Opacity.size());
    std::transform(p.Table2.Opacity.begin(), p.Table2.Opacity.end(), tables.Extinction2.begin(),
                   extinctionOf);
    return tables;
  }
  // Extinction per unit distance, -ln(1 - a), interpolated linearly between the entries: opacity
  // of a segment is then 1 - exp(-tau ds / d0), one exponential per sample, and weights (mattes,
  // surface strength) scale the amount of material, that is tau.
  const TransferTable& table = p.Table;
  const int entries = table.Entries();
  tables.Extinction.resize(entries);
  std::transform(table.Opacity.begin(), table.Opacity.end(), tables.Extinction.begin(), extinctionOf);
  const std::vector<double>& extinction = tables.Extinction;
  if (p.Preintegrated)
  {
    // I(e) = int_0^e tau and J_c(e) = int_0^e c tau over the table index (c tau taken as linear
    // between entries, like tau).
    tables.Cumulative.assign(entries, 0.0);
    tables.CumulativeColour.assign(3 * static_cast<std::size_t>(entries), 0.0);
    for (int e = 1; e < entries; ++e)
    {
      tables.Cumulative[e] = tables.Cumulative[e - 1] + 0.5 * (extinction[e - 1] + extinction[e]);
      for (int c = 0; c < 3; ++c)
      {
        tables.CumulativeColour[3 * e + c] = tables.CumulativeColour[3 * (e - 1) + c] +
          0.5 * (extinction[e - 1] * table.Colour[3 * (e - 1) + c] + extinction[e] * table.Colour[3 * e + c]);
      }
    }
  }
  else
  {
    // The packed single-precision table of the plain loop: extinction, then colour, per entry.
    tables.Packed.resize(4 * static_cast<std::size_t>(entries));
    for (int e = 0; e < entries; ++e)
    {
      tables.Packed[4 * e] = static_cast<float>(extinction[e]);
      for (int c = 0; c < 3; ++c)
      {
        tables.Packed[4 * e + 1 + c] = table.Colour[3 * e + c];
      }
    }
  }
  return tables;
}

void CompositeRows(const float* samples, const PyramidGeometry& pyramid,
                   const CompositeParams& p, double gradientScale, int rowBegin, int rowEnd,
                   float* image)
{
  CompositeRows(samples, pyramid, p, PrepareComposite(p), gradientScale, rowBegin, rowEnd, image);
}

void CompositeRows(const float* samples, const PyramidGeometry& pyramid,
                   const CompositeParams& p, const CompositeTables& tables, double gradientScale,
                   int rowBegin, int rowEnd, float* image)
{
  const bool integrated = p.Preintegrated && p.Mode != CompositeMode::Additive;
  const bool weighted = p.Mask || std::any_of(p.Mattes.begin(), p.Mattes.end(), [](const Matte& m)
                                              { return m.Kind != Matte::DepthRamp; });
  if ((p.Mode == CompositeMode::ColourOpacity || p.Mode == CompositeMode::OpacityOnly) &&
      !integrated && !p.Second && p.Mattes.empty() && !p.Mask)
  {
    PlainRows(samples, pyramid, p, tables, rowBegin, rowEnd, image);
    return;
  }
  const RayGeometry ray(pyramid);
  const int w = pyramid.Width(), h = pyramid.Height(), n = pyramid.Slices;
  const int components = CompositeComponents(p.Mode);
  const TransferTable& table = p.Table;
  const int entries = table.Entries();
  const double scale =
    p.Mode == CompositeMode::Additive ? 0.0 : (entries - 1) / (table.Maximum - table.Minimum);
  const bool needGradient = p.Mode == CompositeMode::Gradient || p.Mode == CompositeMode::Shaded;
  const TransferTable2& table2 = p.Table2;
  const int entries2 = table2.Entries;
  double scale2[2] = { 0.0, 0.0 };
  for (int a = 0; a < 2 && p.Second; ++a)
  {
    scale2[a] = (entries2 - 1) / (table2.Maximum[a] - table2.Minimum[a]);
  }
  const std::vector<double>& extinction = tables.Extinction;
  const std::vector<double>& extinction2 = tables.Extinction2;
  const std::vector<double>& cumulative = tables.Cumulative;
  const std::vector<double>& cumulativeColour = tables.CumulativeColour;
  std::vector<const Matte*> opacityMattes, ramps;
  for (const Matte& m : p.Mattes)
  {
    (m.Kind == Matte::DepthRamp ? ramps : opacityMattes).push_back(&m);
  }

  // Additive over the volume alone: each slice's map from pyramid pixels to the volume's index.
  std::vector<Mat4> inside;
  if (p.Mode == CompositeMode::Additive && p.AdditiveVolume.Dimensions[0] > 0)
  {
    inside.resize(n);
    for (int k = 0; k < n; ++k)
    {
      inside[k] = SliceIndexMap(p.AdditiveVolume, pyramid, k);
    }
  }
  std::optional<VolumeGradientField> source;
  if (needGradient && p.SourceGradient)
  {
    source.emplace(p.SourceGradient, p.SourceGrid);
  }
  std::vector<Vec3> direction(w);          // ray per unit depth, frame mm
  std::vector<double> segment(w), exponent(w);
  std::vector<double> T(w), C(3 * w), A(w), sum(w);
  // Pre-integration: the front end of each pixel's segment (table index, I, J, matte weight).
  std::vector<double> frontIndex, frontIntegral, frontColour, frontWeight;
  if (integrated)
  {
    frontIndex.resize(w);
    frontIntegral.resize(w);
    frontColour.resize(3 * static_cast<std::size_t>(w));
    frontWeight.resize(w);
  }
  // The mask and matte factor of pixel ii's sample on slice k.
  const auto weightAt = [&](int ii, int jj, int k)
  {
    double weight = 1.0;
    if (p.Mask)
    {
      const double m = std::clamp(
        static_cast<double>(p.Mask[(static_cast<std::size_t>(k) * h + jj) * w + ii]), 0.0, 1.0);
      weight *= p.MaskInside ? m : 1.0 - m;
    }
    if (!opacityMattes.empty())
    {
      const Vec3 X = ray.Source + ray.Depths[k] * direction[ii];
      for (const Matte* m : opacityMattes)
      {
        weight *= MatteFactor(*m, X);
      }
    }
    return weight;
  };
  constexpr double Unknown = -1.0; // a front weight not evaluated yet
  for (int jj = rowBegin; jj < rowEnd; ++jj)
  {
    const double v = pyramid.J0 + jj;
    for (int ii = 0; ii < w; ++ii)
    {
      direction[ii] = ray.Minv * Vec3(pyramid.I0 + ii, v, 1.0);
      segment[ii] = ray.DepthStep * direction[ii].norm();
      exponent[ii] = segment[ii] / table.UnitDistance;
      T[ii] = 1.0;
      A[ii] = sum[ii] = C[3 * ii] = C[3 * ii + 1] = C[3 * ii + 2] = 0.0;
    }
    int active = w;
    // Front to back: k = n - 1 is the nearest slice.
    for (int k = n - 1; k >= 0 && active > 0; --k)
    {
      const float* row = samples + (static_cast<std::size_t>(k) * h + jj) * w;
      const double z = ray.Depths[k];
      if (p.Mode == CompositeMode::Additive)
      {
        if (!inside.empty())
        {
          // Only the samples the warp read from the volume (the index as it computed it).
          const Mat4& m = inside[k];
          for (int ii = 0; ii < w; ++ii)
          {
            const double x[3] = { (m(0, 3) + jj * m(0, 1)) + ii * m(0, 0),
                                  (m(1, 3) + jj * m(1, 1)) + ii * m(1, 0),
                                  (m(2, 3) + jj * m(2, 1)) + ii * m(2, 0) };
            if (SampleInsideVolume(x, p.AdditiveVolume, p.AdditiveEndsAtOuterSamples))
            {
              sum[ii] += (row[ii] + p.AdditiveOffset) * segment[ii];
            }
          }
          continue;
        }
        for (int ii = 0; ii < w; ++ii)
        {
          sum[ii] += (row[ii] + p.AdditiveOffset) * segment[ii];
        }
        continue;
      }
      double rampFactor = 1.0;
      for (const Matte* m : ramps)
      {
        const double depth = (z - pyramid.NearDepth) / std::max(1e-12, pyramid.FarDepth - pyramid.NearDepth);
        rampFactor *= std::clamp(1.0 - m->Strength * depth, 0.0, 1.0);
      }
      for (int ii = 0; ii < w; ++ii)
      {
        if (T[ii] < p.TerminationTransmittance)
        {
          continue;
        }
        double tau, colour[3];
        if (p.Second)
        {
          // Continuous classification by the pair of values: bilinear in the two-variable table.
          const float second = p.Second[(static_cast<std::size_t>(k) * h + jj) * w + ii];
          const double t0 = std::clamp((row[ii] - table2.Minimum[0]) * scale2[0], 0.0, entries2 - 1.0);
          const double t1 = std::clamp((second - table2.Minimum[1]) * scale2[1], 0.0, entries2 - 1.0);
          const int e0 = std::min(static_cast<int>(t0), entries2 - 2);
          const int e1 = std::min(static_cast<int>(t1), entries2 - 2);
          const double f0 = t0 - e0, f1 = t1 - e1;
          const std::size_t at = static_cast<std::size_t>(e1) * entries2 + e0;
          const std::size_t corner[4] = { at, at + 1, at + entries2, at + entries2 + 1 };
          const double weight[4] = { (1 - f0) * (1 - f1), f0 * (1 - f1), (1 - f0) * f1, f0 * f1 };
          tau = 0.0;
          colour[0] = colour[1] = colour[2] = 0.0;
          for (int q = 0; q < 4; ++q)
          {
            tau += weight[q] * extinction2[corner[q]];
            for (int c = 0; c < 3; ++c)
            {
              colour[c] += weight[q] * table2.Colour[3 * corner[q] + c];
            }
          }
          if (!(tau > 0.0))
          {
            continue;
          }
          if (weighted)
          {
            tau *= weightAt(ii, jj, k);
          }
        }
        else if (!integrated)
        {
          // Continuous classification.
          const double t = std::clamp((row[ii] - table.Minimum) * scale, 0.0, entries - 1.0);
          const int e = std::min(static_cast<int>(t), entries - 2);
          const double f = t - e;
          tau = (1.0 - f) * extinction[e] + f * extinction[e + 1];
          if (!(tau > 0.0))
          {
            continue;
          }
          for (int c = 0; c < 3; ++c)
          {
            colour[c] = (1.0 - f) * table.Colour[3 * e + c] + f * table.Colour[3 * e + 3 + c];
          }
          if (weighted)
          {
            tau *= weightAt(ii, jj, k);
          }
        }
        else
        {
          const double t = std::clamp((row[ii] - table.Minimum) * scale, 0.0, entries - 1.0);
          const int e = std::min(static_cast<int>(t), entries - 2);
          const double f = t - e;
          // The integrals at this (back) end of the segment; the nearest slice only opens one.
          const double a = extinction[e], b = extinction[e + 1];
          const double integral = cumulative[e] + f * (a + 0.5 * f * (b - a));
          double integralColour[3];
          for (int c = 0; c < 3; ++c)
          {
            const double ca = a * table.Colour[3 * e + c], cb = b * table.Colour[3 * e + 3 + c];
            integralColour[c] = cumulativeColour[3 * e + c] + f * (ca + 0.5 * f * (cb - ca));
          }
          const bool first = k == n - 1;
          const double dt = t - frontIndex[ii], dI = integral - frontIntegral[ii];
          const double front = frontWeight[ii];
          double mid[3] = { 0.0, 0.0, 0.0 };
          if (first)
          {
            tau = 0.0;
          }
          else if (std::abs(dt) > 1e-3)
          {
            tau = dI / dt;
            for (int c = 0; c < 3; ++c)
            {
              // dI and dJ share the sign of dt (tau, c tau >= 0).
              mid[c] = dI != 0.0 ? std::clamp((integralColour[c] - frontColour[3 * ii + c]) / dI, 0.0, 1.0) : 0.0;
            }
          }
          else
          {
            const double tm = 0.5 * (t + frontIndex[ii]);
            const int em = std::min(static_cast<int>(tm), entries - 2);
            const double fm = tm - em;
            tau = (1.0 - fm) * extinction[em] + fm * extinction[em + 1];
            for (int c = 0; c < 3; ++c)
            {
              mid[c] = (1.0 - fm) * table.Colour[3 * em + c] + fm * table.Colour[3 * em + 3 + c];
            }
          }
          frontIndex[ii] = t;
          frontIntegral[ii] = integral;
          for (int c = 0; c < 3; ++c)
          {
            frontColour[3 * ii + c] = integralColour[c];
            colour[c] = mid[c];
          }
          frontWeight[ii] = Unknown;
          if (!(tau > 0.0))
          {
            continue;
          }
          if (weighted)
          {
            const double back = weightAt(ii, jj, k);
            frontWeight[ii] = back;
            tau *= 0.5 * (back + (front == Unknown ? weightAt(ii, jj, k + 1) : front));
          }
        }
        double shade = rampFactor;
        if (needGradient)
        {
          Vec3 g = source ? source->At(ray.Source + z * direction[ii])
                          : Gradient(samples, pyramid, ray, ii, jj, k);
          if (p.Mode == CompositeMode::Shaded)
          {
            // The normal of the nearest surface the sample stands for: of the sample and the
            // front end of its segment (half a slice in front, or the slice in front when
            // pre-integrated), the stronger gradient. The sample alone may lie inside a thin
            // opaque layer, where the gradient is weak and turns: its normal swings with where
            // the surface crosses the slices (dark contour lines).
            const Vec3 front = source
              ? source->At(ray.Source + (z - (integrated ? 1.0 : 0.5) * ray.DepthStep) * direction[ii])
              : Gradient(samples, pyramid, ray, ii, jj, std::min(k + 1, n - 1));
            g = front.squaredNorm() > g.squaredNorm() ? front : g;
          }
          const double magnitude = g.norm();
          if (p.Mode == CompositeMode::Gradient)
          {
            tau *= gradientScale > 0 ? std::min(1.0, magnitude / gradientScale) : 0.0;
          }
          else
          {
            shade *= Lighting(p, g, direction[ii]);
          }
        }
        if (!(tau > 0.0))
        {
          continue;
        }
        // Opacity for this segment's length.
        // Single precision is ample for one segment's opacity (the sums stay double).
        const double a = 1.0 - std::exp(static_cast<float>(-tau * exponent[ii]));
        const double weight = T[ii] * a;
        if (p.Mode != CompositeMode::OpacityOnly)
        {
          for (int c = 0; c < 3; ++c)
          {
            C[3 * ii + c] += weight * shade * colour[c];
          }
        }
        A[ii] += weight;
        T[ii] *= 1.0 - a;
        if (T[ii] < p.TerminationTransmittance)
        {
          --active;
        }
      }
    }
    float* out = image + static_cast<std::size_t>(jj) * w * components;
    for (int ii = 0; ii < w; ++ii)
    {
      if (components == 1)
      {
        out[ii] = static_cast<float>(sum[ii]);
        continue;
      }
      const bool grey = p.Mode == CompositeMode::OpacityOnly;
      for (int c = 0; c < 3; ++c)
      {
        out[4 * ii + c] = static_cast<float>(grey ? A[ii] : C[3 * ii + c]);
      }
      out[4 * ii + 3] = static_cast<float>(A[ii]);
    }
  }
}
} // namespace af
