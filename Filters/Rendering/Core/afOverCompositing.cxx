#include "afOverCompositing.h"

#include "afCompositeRows.h"
#include "afPlainCompositing.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace af
{
namespace
{
/// Extinction of an opaque table entry (opacity 1): exp(-50) is below any transmittance that
/// matters.
constexpr double MaximumExtinction = 50.0;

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

namespace
{
/// The source volume's grid, when its gradients are given.
std::string CheckSourceGrid(const CompositeParams& p)
{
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
  return "";
}

/// Additive: the grid of the volume the radiograph integrates, when it is given.
std::string CheckRadiographVolume(const CompositeParams& p)
{
  const GridGeometry& g = p.AdditiveVolume;
  if (g.Dimensions[0] != 0 || g.Dimensions[1] != 0 || g.Dimensions[2] != 0)
  {
    return CheckGrid(g, "the volume of the radiograph");
  }
  return "";
}

/// The transfer table (or the two-variable one), its unit distance and its opacities.
std::string CheckTables(const CompositeParams& p)
{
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
  return "";
}

/// The gradient scale, the lighting coefficients and the lights.
std::string CheckLighting(const CompositeParams& p)
{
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
  return "";
}

/// Every matte's shape and feather.
std::string CheckMattes(const CompositeParams& p)
{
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

} // namespace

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
  const std::string problem = CheckSourceGrid(p);
  if (!problem.empty() || p.Mode == CompositeMode::Additive)
  {
    return problem.empty() ? CheckRadiographVolume(p) : problem;
  }
  for (const auto check : { CheckTables, CheckLighting, CheckMattes })
  {
    const std::string problem = check(p);
    if (!problem.empty())
    {
      return problem;
    }
  }
  return "";
}

Vec3 PyramidGradient(const float* samples, const PyramidGeometry& pyramid, int ii, int jj, int k)
{
  return PyramidGradient(samples, pyramid, RayGeometry(pyramid), ii, jj, k);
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
        magnitudes.push_back(PyramidGradient(samples, pyramid, ray, ii, jj, k).norm());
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
  if (p.Mode == CompositeMode::Additive)
  {
    AdditiveRows(samples, pyramid, p, rowBegin, rowEnd, image);
    return;
  }
  if ((p.Mode == CompositeMode::ColourOpacity || p.Mode == CompositeMode::OpacityOnly) &&
      !p.Preintegrated && !p.Second && p.Mattes.empty() && !p.Mask)
  {
    PlainRows(samples, pyramid, p, tables, rowBegin, rowEnd, image);
    return;
  }
  OverModeRows(samples, pyramid, p, tables, gradientScale, rowBegin, rowEnd, image);
}

void StraightAlphaBytes(const float* rendering, int components, float greyScale,
                        std::size_t begin, std::size_t end, unsigned char* out)
{
  // NaN (a pixel with no value) as 0: std::clamp would let it through to lround.
  const auto byte = [](double x)
  { return static_cast<unsigned char>(std::lround(255.0 * (x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0))); };
  for (std::size_t i = begin; i < end; ++i)
  {
    unsigned char* texel = out + 4 * i;
    if (components == 1)
    {
      texel[0] = texel[1] = texel[2] = 255;
      texel[3] = byte(rendering[i] * greyScale);
      continue;
    }
    const float* rgba = rendering + 4 * i;
    const double a = rgba[3];
    for (int k = 0; k < 3; ++k)
    {
      texel[k] = byte(a > 0 ? rgba[k] / a : 0.0);
    }
    texel[3] = byte(a);
  }
}
} // namespace af
