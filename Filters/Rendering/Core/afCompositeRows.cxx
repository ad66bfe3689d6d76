#include "afCompositeRows.h"
#include "afNegativeExp.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <optional>

namespace af
{
namespace
{
/// Sample of the pyramid with the index clamped to its extent.
inline float At(const float* samples, int w, int h, int n, int i, int j, int k)
{
  i = std::clamp(i, 0, w - 1);
  j = std::clamp(j, 0, h - 1);
  k = std::clamp(k, 0, n - 1);
  return samples[(static_cast<std::size_t>(k) * h + j) * w + i];
}

/// The over modes in double precision, for whatever the plain loop does not do (mattes, the mask,
/// gradients and shading, pre-integration, two variables): what all rows share, and one function
/// for each step of a sample: classify, weigh, shade, accumulate.
class OverRows
{
public:
  OverRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
           const CompositeTables& tables, double gradientScale);
  void Render(int rowBegin, int rowEnd, float* image);

private:
  void StartRow(int jj);
  double RampFactor(double z) const;
  void Sample(const float* row, int ii, int jj, int k, double rampFactor);
  bool ClassifyPair(const float* row, int ii, int jj, int k, double& tau, double colour[3]) const;
  bool ClassifySample(float value, double& tau, double colour[3]) const;
  bool ClassifySegment(const float* row, int ii, int jj, int k, double& tau, double colour[3]);
  double Weight(int ii, int jj, int k) const;
  void Shade(int ii, int jj, int k, double& tau, double& shade) const;
  void Accumulate(int ii, double tau, double shade, const double colour[3]);
  void WriteRow(int jj, float* image) const;

  const float* Samples;
  const PyramidGeometry& Pyramid;
  const CompositeParams& P;
  const CompositeTables& Tables;
  const double GradientScale;
  const RayGeometry Ray;
  const int W, H, N;
  const bool Integrated, Weighted, NeedGradient;
  int Entries = 0, Entries2 = 0;
  double Scale = 0.0, Scale2[2] = { 0.0, 0.0 };
  std::vector<const Matte*> OpacityMattes, Ramps;
  std::optional<VolumeGradientField> Source;
  // The row's rays (per unit depth, frame mm), segments and accumulators; pre-integration: the
  // front end of each pixel's segment (table index, I, J, matte weight).
  std::vector<Vec3> Direction;
  std::vector<RayLighting> Lighting; ///< Shaded: each ray's, made once per row
  std::vector<double> Segment, Exponent, T, C, A;
  std::vector<double> FrontIndex, FrontIntegral, FrontColour, FrontWeight;
  int Active = 0;                         ///< pixels of the row not terminated yet
  static constexpr double Unknown = -1.0; ///< a front weight not evaluated yet
};

OverRows::OverRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
                   const CompositeTables& tables, double gradientScale)
  : Samples(samples)
  , Pyramid(pyramid)
  , P(p)
  , Tables(tables)
  , GradientScale(gradientScale)
  , Ray(pyramid)
  , W(pyramid.Width())
  , H(pyramid.Height())
  , N(pyramid.Slices)
  , Integrated(p.Preintegrated)
  , Weighted(p.Mask ||
             std::any_of(p.Mattes.begin(), p.Mattes.end(),
                         [](const Matte& m) { return m.Kind != Matte::DepthRamp; }))
  , NeedGradient(p.Mode == CompositeMode::Gradient || p.Mode == CompositeMode::Shaded)
{
  this->Entries = p.Table.Entries();
  this->Scale = (this->Entries - 1) / (p.Table.Maximum - p.Table.Minimum);
  this->Entries2 = p.Table2.Entries;
  for (int a = 0; a < 2 && p.Second; ++a)
  {
    this->Scale2[a] = (this->Entries2 - 1) / (p.Table2.Maximum[a] - p.Table2.Minimum[a]);
  }
  for (const Matte& m : p.Mattes)
  {
    (m.Kind == Matte::DepthRamp ? this->Ramps : this->OpacityMattes).push_back(&m);
  }
  if (this->NeedGradient && p.SourceGradient)
  {
    this->Source.emplace(p.SourceGradient, p.SourceGrid);
  }
  this->Direction.resize(this->W);
  if (p.Mode == CompositeMode::Shaded)
  {
    this->Lighting.resize(this->W);
  }
  for (std::vector<double>* buffer : { &this->Segment, &this->Exponent, &this->T, &this->A })
  {
    buffer->resize(this->W);
  }
  this->C.resize(3 * static_cast<std::size_t>(this->W));
  if (this->Integrated)
  {
    this->FrontIndex.resize(this->W);
    this->FrontIntegral.resize(this->W);
    this->FrontColour.resize(3 * static_cast<std::size_t>(this->W));
    this->FrontWeight.resize(this->W);
  }
}

void OverRows::Render(int rowBegin, int rowEnd, float* image)
{
  for (int jj = rowBegin; jj < rowEnd; ++jj)
  {
    this->StartRow(jj);
    // Front to back: k = n - 1 is the nearest slice.
    for (int k = this->N - 1; k >= 0 && this->Active > 0; --k)
    {
      const float* row = this->Samples + (static_cast<std::size_t>(k) * this->H + jj) * this->W;
      const double rampFactor = this->RampFactor(this->Ray.Depths[k]);
      for (int ii = 0; ii < this->W; ++ii)
      {
        this->Sample(row, ii, jj, k, rampFactor);
      }
    }
    this->WriteRow(jj, image);
  }
}

/// The row's rays and segments; transparent, black accumulators.
void OverRows::StartRow(int jj)
{
  const double v = this->Pyramid.J0 + jj;
  for (int ii = 0; ii < this->W; ++ii)
  {
    this->Direction[ii] = this->Ray.Minv * Vec3(this->Pyramid.I0 + ii, v, 1.0);
    this->Segment[ii] = this->Ray.DepthStep * this->Direction[ii].norm();
    this->Exponent[ii] = this->Segment[ii] / this->P.Table.UnitDistance;
    if (!this->Lighting.empty())
    {
      PrepareLighting(this->P, this->Direction[ii], this->Lighting[ii]);
    }
    this->T[ii] = 1.0;
    this->A[ii] = this->C[3 * ii] = this->C[3 * ii + 1] = this->C[3 * ii + 2] = 0.0;
  }
  this->Active = this->W;
}

/// Depth cueing: the colour factor of the slice at depth z.
double OverRows::RampFactor(double z) const
{
  double factor = 1.0;
  for (const Matte* m : this->Ramps)
  {
    const double depth = (z - this->Pyramid.NearDepth) /
      std::max(1e-12, this->Pyramid.FarDepth - this->Pyramid.NearDepth);
    factor *= std::clamp(1.0 - m->Strength * depth, 0.0, 1.0);
  }
  return factor;
}

/// Pixel ii's sample on slice k: classified, weighed, shaded and composited behind what is in
/// front of it, unless its ray has stopped or it adds nothing.
void OverRows::Sample(const float* row, int ii, int jj, int k, double rampFactor)
{
  if (this->T[ii] < this->P.TerminationTransmittance)
  {
    return;
  }
  double tau, colour[3];
  if (this->P.Second || !this->Integrated)
  {
    const bool classified = this->P.Second ? this->ClassifyPair(row, ii, jj, k, tau, colour)
                                           : this->ClassifySample(row[ii], tau, colour);
    if (!classified)
    {
      return;
    }
    if (this->Weighted)
    {
      tau *= this->Weight(ii, jj, k);
    }
  }
  else if (!this->ClassifySegment(row, ii, jj, k, tau, colour))
  {
    return;
  }
  double shade = rampFactor;
  if (this->NeedGradient)
  {
    this->Shade(ii, jj, k, tau, shade);
  }
  if (!(tau > 0.0))
  {
    return;
  }
  this->Accumulate(ii, tau, shade, colour);
}

/// Continuous classification by the pair of values: bilinear in the two-variable table; false
/// where the pair is transparent.
bool OverRows::ClassifyPair(const float* row, int ii, int jj, int k, double& tau,
                            double colour[3]) const
{
  const TransferTable2& table2 = this->P.Table2;
  const int entries2 = this->Entries2;
  const float second = this->P.Second[(static_cast<std::size_t>(k) * this->H + jj) * this->W + ii];
  const double t0 = TableCoordinate(row[ii], table2.Minimum[0], this->Scale2[0], entries2);
  const double t1 = TableCoordinate(second, table2.Minimum[1], this->Scale2[1], entries2);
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
    tau += weight[q] * this->Tables.Extinction2[corner[q]];
    for (int c = 0; c < 3; ++c)
    {
      colour[c] += weight[q] * table2.Colour[3 * corner[q] + c];
    }
  }
  return tau > 0.0;
}

/// Continuous classification: linear in the table; false where the value is transparent.
bool OverRows::ClassifySample(float value, double& tau, double colour[3]) const
{
  const TransferTable& table = this->P.Table;
  const std::vector<double>& extinction = this->Tables.Extinction;
  const double t = TableCoordinate(value, table.Minimum, this->Scale, this->Entries);
  const int e = std::min(static_cast<int>(t), this->Entries - 2);
  const double f = t - e;
  tau = (1.0 - f) * extinction[e] + f * extinction[e + 1];
  for (int c = 0; c < 3; ++c)
  {
    colour[c] = (1.0 - f) * table.Colour[3 * e + c] + f * table.Colour[3 * e + 3 + c];
  }
  return tau > 0.0;
}

/// Pre-integrated classification of the segment from the slice in front to this one (the nearest
/// slice only opens one), weighed by the mean of its ends' weights; false where it is transparent.
bool OverRows::ClassifySegment(const float* row, int ii, int jj, int k, double& tau,
                               double colour[3])
{
  const TransferTable& table = this->P.Table;
  const std::vector<double>& extinction = this->Tables.Extinction;
  const int entries = this->Entries;
  const double t = TableCoordinate(row[ii], table.Minimum, this->Scale, entries);
  const int e = std::min(static_cast<int>(t), entries - 2);
  const double f = t - e;
  // The integrals at this (back) end of the segment.
  const double a = extinction[e], b = extinction[e + 1];
  const double integral = this->Tables.Cumulative[e] + f * (a + 0.5 * f * (b - a));
  double integralColour[3];
  for (int c = 0; c < 3; ++c)
  {
    const double ca = a * table.Colour[3 * e + c], cb = b * table.Colour[3 * e + 3 + c];
    integralColour[c] = this->Tables.CumulativeColour[3 * e + c] + f * (ca + 0.5 * f * (cb - ca));
  }
  const double dt = t - this->FrontIndex[ii], dI = integral - this->FrontIntegral[ii];
  const double front = this->FrontWeight[ii];
  double mid[3] = { 0.0, 0.0, 0.0 };
  if (k == this->N - 1)
  {
    tau = 0.0;
  }
  else if (std::abs(dt) > 1e-3)
  {
    tau = dI / dt;
    for (int c = 0; c < 3; ++c)
    {
      // dI and dJ share the sign of dt (tau, c tau >= 0).
      mid[c] = dI != 0.0
        ? std::clamp((integralColour[c] - this->FrontColour[3 * ii + c]) / dI, 0.0, 1.0)
        : 0.0;
    }
  }
  else
  {
    const double tm = 0.5 * (t + this->FrontIndex[ii]);
    const int em = std::min(static_cast<int>(tm), entries - 2);
    const double fm = tm - em;
    tau = (1.0 - fm) * extinction[em] + fm * extinction[em + 1];
    for (int c = 0; c < 3; ++c)
    {
      mid[c] = (1.0 - fm) * table.Colour[3 * em + c] + fm * table.Colour[3 * em + 3 + c];
    }
  }
  this->FrontIndex[ii] = t;
  this->FrontIntegral[ii] = integral;
  for (int c = 0; c < 3; ++c)
  {
    this->FrontColour[3 * ii + c] = integralColour[c];
    colour[c] = mid[c];
  }
  this->FrontWeight[ii] = Unknown;
  if (!(tau > 0.0))
  {
    return false;
  }
  if (this->Weighted)
  {
    const double back = this->Weight(ii, jj, k);
    this->FrontWeight[ii] = back;
    tau *= 0.5 * (back + (front == Unknown ? this->Weight(ii, jj, k + 1) : front));
  }
  return true;
}

/// The mask and matte factor of pixel ii's sample on slice k.
double OverRows::Weight(int ii, int jj, int k) const
{
  double weight = 1.0;
  if (this->P.Mask)
  {
    const double m =
      std::clamp(static_cast<double>(
                   this->P.Mask[(static_cast<std::size_t>(k) * this->H + jj) * this->W + ii]),
                 0.0, 1.0);
    weight *= this->P.MaskInside ? m : 1.0 - m;
  }
  if (!this->OpacityMattes.empty())
  {
    const Vec3 X = this->Ray.Source + this->Ray.Depths[k] * this->Direction[ii];
    for (const Matte* m : this->OpacityMattes)
    {
      weight *= MatteFactor(*m, X);
    }
  }
  return weight;
}

/// Gradient: the extinction times the surface strength; Shaded: the shade times the lighting.
void OverRows::Shade(int ii, int jj, int k, double& tau, double& shade) const
{
  const double z = this->Ray.Depths[k];
  Vec3 g = this->Source ? this->Source->At(this->Ray.Source + z * this->Direction[ii])
                        : PyramidGradient(this->Samples, this->Pyramid, this->Ray, ii, jj, k);
  if (this->P.Mode == CompositeMode::Shaded)
  {
    // The normal of the nearest surface the sample stands for: of the sample and the front end of
    // its segment (half a slice in front, or the slice in front when pre-integrated), the stronger
    // gradient. The sample alone may lie inside a thin opaque layer, where the gradient is weak
    // and turns: its normal swings with where the surface crosses the slices (dark contour lines).
    const Vec3 front = this->Source
      ? this->Source->At(this->Ray.Source +
                         (z - (this->Integrated ? 1.0 : 0.5) * this->Ray.DepthStep) *
                           this->Direction[ii])
      : PyramidGradient(this->Samples, this->Pyramid, this->Ray, ii, jj,
                        std::min(k + 1, this->N - 1));
    g = front.squaredNorm() > g.squaredNorm() ? front : g;
    shade *= af::Lighting(this->P, g, this->Lighting[ii]);
    return;
  }
  const double magnitude = g.norm();
  tau *= this->GradientScale > 0 ? std::min(1.0, magnitude / this->GradientScale) : 0.0;
}

/// The sample's opacity for its segment's length, composited behind the pixel's accumulators.
void OverRows::Accumulate(int ii, double tau, double shade, const double colour[3])
{
  // Single precision is ample for one segment's opacity (the sums stay double); the kernels'
  // exponential, so that the fused path's Shaded lanes give the same bits.
  const double a = 1.0 - NegativeExp(static_cast<float>(-tau * this->Exponent[ii]));
  const double weight = this->T[ii] * a;
  if (this->P.Mode != CompositeMode::OpacityOnly)
  {
    for (int c = 0; c < 3; ++c)
    {
      this->C[3 * ii + c] += weight * shade * colour[c];
    }
  }
  this->A[ii] += weight;
  this->T[ii] *= 1.0 - a;
  if (this->T[ii] < this->P.TerminationTransmittance)
  {
    --this->Active;
  }
}

/// Premultiplied RGBA, or the opacity as grey (Opacity Only).
void OverRows::WriteRow(int jj, float* image) const
{
  float* out = image + static_cast<std::size_t>(jj) * this->W * 4;
  const bool grey = this->P.Mode == CompositeMode::OpacityOnly;
  for (int ii = 0; ii < this->W; ++ii)
  {
    for (int c = 0; c < 3; ++c)
    {
      out[4 * ii + c] = static_cast<float>(grey ? this->A[ii] : this->C[3 * ii + c]);
    }
    out[4 * ii + 3] = static_cast<float>(this->A[ii]);
  }
}
} // namespace

RayGeometry::RayGeometry(const PyramidGeometry& pyramid)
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

Vec3 PyramidGradient(const float* samples, const PyramidGeometry& pyramid, const RayGeometry& ray,
                     int ii, int jj, int k)
{
  const int w = pyramid.Width(), h = pyramid.Height(), n = pyramid.Slices;
  const double gi =
    0.5 * (At(samples, w, h, n, ii + 1, jj, k) - At(samples, w, h, n, ii - 1, jj, k));
  const double gj =
    0.5 * (At(samples, w, h, n, ii, jj + 1, k) - At(samples, w, h, n, ii, jj - 1, k));
  const double gk =
    0.5 * (At(samples, w, h, n, ii, jj, k + 1) - At(samples, w, h, n, ii, jj, k - 1));
  const double z = ray.Depths[k];
  const double u = pyramid.I0 + ii, v = pyramid.J0 + jj;
  const Vec3 local(gi / z, gj / z, -(u * gi + v * gj) / z - gk / ray.DepthStep);
  return ray.Mt * local;
}

void AdditiveRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
                  int rowBegin, int rowEnd, float* image)
{
  const RayGeometry ray(pyramid);
  const int w = pyramid.Width(), h = pyramid.Height(), n = pyramid.Slices;
  // Over the volume alone: each slice's map from pyramid pixels to the volume's index.
  std::vector<Mat4> inside;
  if (p.AdditiveVolume.Dimensions[0] > 0)
  {
    inside.resize(n);
    for (int k = 0; k < n; ++k)
    {
      inside[k] = SliceIndexMap(p.AdditiveVolume, pyramid, k);
    }
  }
  std::vector<double> segment(w), sum(w);
  for (int jj = rowBegin; jj < rowEnd; ++jj)
  {
    const double v = pyramid.J0 + jj;
    for (int ii = 0; ii < w; ++ii)
    {
      const Vec3 direction = ray.Minv * Vec3(pyramid.I0 + ii, v, 1.0);
      segment[ii] = ray.DepthStep * direction.norm();
      sum[ii] = 0.0;
    }
    // Front to back: k = n - 1 is the nearest slice.
    for (int k = n - 1; k >= 0; --k)
    {
      const float* row = samples + (static_cast<std::size_t>(k) * h + jj) * w;
      for (int ii = 0; ii < w; ++ii)
      {
        if (!inside.empty())
        {
          // Only the samples the warp read from the volume (the index as it computed it).
          const Mat4& m = inside[k];
          const double x[3] = { (m(0, 3) + jj * m(0, 1)) + ii * m(0, 0),
                                (m(1, 3) + jj * m(1, 1)) + ii * m(1, 0),
                                (m(2, 3) + jj * m(2, 1)) + ii * m(2, 0) };
          if (!SampleInsideVolume(x, p.AdditiveVolume, p.AdditiveEndsAtOuterSamples))
          {
            continue;
          }
        }
        if (std::isnan(row[ii]))
        {
          continue; // a sample with no value adds nothing, as one outside the volume
        }
        sum[ii] += (row[ii] + p.AdditiveOffset) * segment[ii];
      }
    }
    float* out = image + static_cast<std::size_t>(jj) * w;
    for (int ii = 0; ii < w; ++ii)
    {
      out[ii] = static_cast<float>(sum[ii]);
    }
  }
}

void OverModeRows(const float* samples, const PyramidGeometry& pyramid, const CompositeParams& p,
                  const CompositeTables& tables, double gradientScale, int rowBegin, int rowEnd,
                  float* image)
{
  OverRows(samples, pyramid, p, tables, gradientScale).Render(rowBegin, rowEnd, image);
}
} // namespace af
