#include "afRenderingPSF.h"

#include "afOverCompositing.h"
#include "afProjection.h"
#include "afPsfAnalysis.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>

namespace af
{
namespace
{
const double NaN = std::numeric_limits<double>::quiet_NaN();
using ComplexMatrix = Eigen::MatrixXcd;
/// The single-voxel volume's size for the local kernels (nearest, linear, Catmull-Rom: a voxel's
/// reach is 2 voxels), and its half size for the cubic B-spline, whose prefilter spreads one voxel
/// into coefficients falling as 0.27^n: at 6 voxels 4e-4 of the peak (a 9-voxel volume cut them at
/// 0.005 and moved an aligned voxel's centroid by 0.02 px; now 0.002).
constexpr int VoxelBox = 9;
constexpr int BSplineHalfBox = 6;

/// The grid of a single voxel at `centre`: `box` voxels a side, the middle one on the centre.
GridGeometry SingleVoxelGrid(const Vec3& centre, const Mat3& direction, const Vec3& spacing,
                             int box)
{
  GridGeometry g;
  g.Dimensions = { box, box, box };
  g.Spacing = spacing;
  g.Direction = direction;
  const int c = box / 2;
  g.Origin = centre - direction * spacing.cwiseProduct(Vec3(c, c, c));
  return g;
}

/// The single-voxel volume's size: the kernel's room, and for a pyramid that blurs it
/// (antialiasing, feather) three of the pyramid's sigmas (and a tenth more) beyond the local
/// kernels' room, so that the blur's mirrored ends fold nothing back into the PSF.
int SingleVoxelBox(const Mat34& P, const Vec3& centre, const Mat3& direction, const Vec3& spacing,
                   const PyramidParams& given)
{
  PyramidParams params = given;
  params.ImageSize[0] = params.ImageSize[1] = 1 << 20;
  params.PixelStep = 1;
  PyramidGeometry pyramid;
  if (!PlanPyramid(SingleVoxelGrid(centre, direction, spacing, VoxelBox), P, params, pyramid)
         .empty())
  {
    return VoxelBox; // the rendering reports the problem
  }
  const double reach = std::ceil(3.3 * pyramid.BlurSigma() / spacing.minCoeff());
  const int least = params.Interpolation == Kernel::CubicBSpline ? BSplineHalfBox : VoxelBox / 2;
  return 2 * std::max(least, static_cast<int>(std::min(reach, 60.0)) + 2) + 1;
}

void Serial(std::size_t count, const std::function<void(std::size_t, std::size_t)>& work)
{
  work(0, count);
}

Mat3 Rotation(const Vec3& degrees)
{
  const Vec3 r = degrees * (Pi / 180.0);
  return (Eigen::AngleAxisd(r(2), Vec3::UnitZ()) * Eigen::AngleAxisd(r(1), Vec3::UnitY()) *
          Eigen::AngleAxisd(r(0), Vec3::UnitX()))
    .toRotationMatrix();
}

/// The Additive rendering of `voxels` on grid g through P: pixels (u, v, value) of the pyramid's
/// rectangle, every pixel.
std::string RenderAdditive(const std::vector<float>& voxels, const GridGeometry& g, const Mat34& P,
                           const PyramidParams& given, std::vector<Vec3>& pixels)
{
  PyramidParams params = given;
  params.ImageSize[0] = params.ImageSize[1] = 1 << 20; // the detector's size does not matter here
  params.Fill = 0.0f;
  params.PixelStep = 1;
  PyramidGeometry pyramid;
  std::string problem = PlanPyramid(g, P, params, pyramid);
  if (!problem.empty())
  {
    return problem;
  }
  const std::vector<float> prepared =
    PreparePyramidInput(voxels.data(), g, pyramid, params, Serial);
  const float* source = prepared.empty() ? voxels.data() : prepared.data();
  const std::size_t count = static_cast<std::size_t>(pyramid.Width()) * pyramid.Height();
  std::vector<float> samples(count * pyramid.Slices), image(count);
  ResamplePyramidSlices(source, g, pyramid, params, 0, pyramid.Slices, samples.data());
  CompositeParams composite;
  composite.Mode = CompositeMode::Additive;
  CompositeRows(samples.data(), pyramid, composite, 0.0, 0, pyramid.Height(), image.data());
  pixels.clear();
  for (int jj = 0; jj < pyramid.Height(); ++jj)
  {
    for (int ii = 0; ii < pyramid.Width(); ++ii)
    {
      pixels.emplace_back(pyramid.I0 + ii, pyramid.J0 + jj,
                          image[static_cast<std::size_t>(jj) * pyramid.Width() + ii]);
    }
  }
  return "";
}

/// The u and v profiles of a v-major MtfSize x MtfSize grid from f = 0 (its centre) to 0.5.
void Profiles(const std::vector<double>& grid, int size, std::vector<double>& alongU,
              std::vector<double>& alongV)
{
  const int c = size / 2;
  alongU.clear();
  alongV.clear();
  for (int m = c; m < size; ++m)
  {
    alongU.push_back(grid[static_cast<std::size_t>(c) * size + m]);
    alongV.push_back(grid[static_cast<std::size_t>(m) * size + c]);
  }
}

/// RenderSingleVoxel in a volume of `box` voxels a side (SingleVoxelBox).
std::string RenderVoxelInBox(const Mat34& P, const Vec3& centre, const Mat3& direction,
                             const Vec3& spacing, const PyramidParams& params, int box,
                             std::vector<Vec3>& samples)
{
  const GridGeometry g = SingleVoxelGrid(centre, direction, spacing, box);
  const int c = box / 2;
  std::vector<float> voxels(VoxelCount(g), 0.0f);
  voxels[static_cast<std::size_t>(c) * (box * box + box + 1)] = 1.0f;
  std::vector<Vec3> pixels;
  const std::string problem = RenderAdditive(voxels, g, P, params, pixels);
  if (!problem.empty())
  {
    return problem;
  }
  const Vec2 at = Project(P, centre);
  samples.clear();
  for (const Vec3& p : pixels)
  {
    samples.emplace_back(p(0) - at(0), p(1) - at(1), p(2));
  }
  return "";
}

/// Scattered PSF samples: offsets from P X (pixels) and values, of every voxel rendered.
struct Scatter
{
  std::vector<double> U, V, W;
  double Total = 0.0;
  /// Each voxel's centroid offset from P X: sums of squares and the largest, along u and v.
  double CentroidSquares[2] = { 0.0, 0.0 }, CentroidLargest[2] = { 0.0, 0.0 };
  int Voxels = 0;
};

/// Render `count` voxels at random sub-voxel offsets around the centre on grid direction D.
std::string GatherVoxels(const PsfGeometry& geometry, const Mat3& D, const PyramidParams& pyramid,
                         int count, std::mt19937& rng, Scatter& scatter,
                         const std::function<bool()>& next)
{
  std::uniform_real_distribution<double> phase(-0.5, 0.5);
  std::vector<Vec3> samples;
  // The slices stay where they are while the voxel moves, as a volume's slices stay while its
  // voxels lie at every depth: a depth range fixed around the centre (planned from each voxel's
  // own box, the slices would follow the voxel and the PSF would show one slice phase per turn).
  PyramidParams fixed = pyramid;
  Mat34 normalised = geometry.P;
  NormalizeProjection(normalised);
  const double depth = ProjectiveDepth(normalised, geometry.Centre);
  const int box = SingleVoxelBox(geometry.P, geometry.Centre, D, geometry.Spacing, pyramid);
  const double reach = (box / 2 + 1) * std::sqrt(3.0) * geometry.Spacing.maxCoeff();
  fixed.DepthRange[0] = std::max(depth - reach, 0.5 * depth);
  fixed.DepthRange[1] = depth + reach;
  if (!(fixed.SliceSpacing > 0))
  {
    fixed.SliceSpacing = geometry.Spacing.minCoeff(); // the pyramid's own default
  }
  for (int n = 0; n < count; ++n)
  {
    const Vec3 offset(phase(rng), phase(rng), phase(rng));
    const Vec3 centre = geometry.Centre + D * geometry.Spacing.cwiseProduct(offset);
    // The box the depth range was planned for, the same for every voxel.
    const std::string problem =
      RenderVoxelInBox(geometry.P, centre, D, geometry.Spacing, fixed, box, samples);
    if (!problem.empty())
    {
      return problem;
    }
    // Zeros too: they are measurements of the PSF's tails (a width at a tenth needs them).
    Vec3 moments = Vec3::Zero();
    for (const Vec3& s : samples)
    {
      scatter.U.push_back(s(0));
      scatter.V.push_back(s(1));
      scatter.W.push_back(s(2));
      scatter.Total += s(2);
      moments += s(2) * Vec3(s(0), s(1), 1.0);
    }
    if (moments(2) > 0)
    {
      for (int a = 0; a < 2; ++a)
      {
        const double offset = moments(a) / moments(2);
        scatter.CentroidSquares[a] += offset * offset;
        scatter.CentroidLargest[a] = std::max(scatter.CentroidLargest[a], std::abs(offset));
      }
      ++scatter.Voxels;
    }
    if (!next())
    {
      return "stopped";
    }
  }
  if (!(scatter.Total > 0))
  {
    return "the voxels rendered empty; check the camera and the kernel";
  }
  return "";
}

/// The 2D PSF: the samples' mean in bins of 1/O pixel, 2 R O + 1 a side, scaled to the peak
/// (which it returns); NaN where no sample fell.
double BinPsf2D(const Scatter& scatter, int O, int R, PsfResult& result)
{
  const int size = 2 * R * O + 1;
  result.GridSize = size;
  result.Bin = 1.0 / O;
  std::vector<double> sum(static_cast<std::size_t>(size) * size, 0.0), count(sum.size(), 0.0);
  for (std::size_t s = 0; s < scatter.W.size(); ++s)
  {
    const long bx = std::lround(scatter.U[s] * O) + R * O,
               by = std::lround(scatter.V[s] * O) + R * O;
    if (bx >= 0 && by >= 0 && bx < size && by < size)
    {
      sum[by * size + bx] += scatter.W[s];
      count[by * size + bx] += 1.0;
    }
  }
  result.Psf.assign(sum.size(), NaN);
  double peak = 0.0;
  for (std::size_t b = 0; b < sum.size(); ++b)
  {
    if (count[b] > 0)
    {
      result.Psf[b] = sum[b] / count[b];
      peak = std::max(peak, result.Psf[b]);
    }
  }
  for (double& p : result.Psf)
  {
    p /= peak;
  }
  return peak;
}

/// A profile's empty bins take the line between their neighbours (the ends stay NaN); the profile
/// and its scattered samples are then scaled to its own peak.
void FinishProfile(std::vector<double>& p, std::vector<Vec2>& along)
{
  int last = -1;
  for (int b = 0; b < static_cast<int>(p.size()); ++b)
  {
    if (!std::isfinite(p[b]))
    {
      continue;
    }
    for (int gap = last + 1; last >= 0 && gap < b; ++gap)
    {
      p[gap] = p[last] + (p[b] - p[last]) * (gap - last) / (b - last);
    }
    last = b;
  }
  double top = 0.0;
  for (double v : p)
  {
    top = std::isfinite(v) ? std::max(top, v) : top;
  }
  for (double& v : p)
  {
    v = top > 0 ? v / top : v;
  }
  for (Vec2& q : along)
  {
    q(1) = top > 0 ? q(1) / top : q(1);
  }
}

/// The profiles: the samples within half a bin of the line through the centre, binned along
/// the line twice as finely as the 2D grid (a bin's average flattens a sharp peak: the tent's
/// reads about 3 % wide at 1/8 px), and their widths.
void PsfProfiles(const Scatter& scatter, int O, int R, double peak, PsfResult& result)
{
  const int fine = 2 * O, length = 2 * R * fine + 1;
  result.ProfileBin = 1.0 / fine;
  std::vector<double> profile[2], hits[2];
  std::vector<Vec2> along[2];
  for (int axis = 0; axis < 2; ++axis)
  {
    profile[axis].assign(length, 0.0);
    hits[axis].assign(length, 0.0);
  }
  for (std::size_t s = 0; s < scatter.W.size(); ++s)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      const double on = axis == 0 ? scatter.U[s] : scatter.V[s],
                   off = axis == 0 ? scatter.V[s] : scatter.U[s];
      if (std::abs(off) > 0.5 / O)
      {
        continue;
      }
      along[axis].emplace_back(on, scatter.W[s] / peak);
      const long b = std::lround(on * fine) + R * fine;
      if (b >= 0 && b < length)
      {
        profile[axis][b] += scatter.W[s] / peak;
        hits[axis][b] += 1.0;
      }
    }
  }
  for (int axis = 0; axis < 2; ++axis)
  {
    std::vector<double>& p = profile[axis];
    for (int b = 0; b < length; ++b)
    {
      p[b] = hits[axis][b] > 0 ? p[b] / hits[axis][b] : NaN;
    }
    FinishProfile(p, along[axis]);
  }
  result.Horizontal = profile[0];
  result.Vertical = profile[1];
  result.Widths[0] = ProfileWidths(result.Horizontal, result.ProfileBin, along[0]);
  result.Widths[1] = ProfileWidths(result.Vertical, result.ProfileBin, along[1]);
}

/// The binned, peak-normalised 2D PSF of the samples, its profiles through the centre and their
/// widths.
void BinPsf(const Scatter& scatter, int O, int R, PsfResult& result)
{
  PsfProfiles(scatter, O, R, BinPsf2D(scatter, O, R, result), result);
}

/// The plane of random voxels of the field experiment and the window it is seen through: the
/// grid's plane that faces the camera most, covering the window and a margin.
struct RandomField
{
  int Normal = 0, In0 = 1, In1 = 2; ///< the grid axes: across the plane, and in it
  int N0 = 0, N1 = 0;               ///< voxels along In0, In1
  GridGeometry Grid;
  int X0 = 0, Y0 = 0; ///< the window's first pixel
  int Size = 0;       ///< the window's side, pixels

  /// The Hann weight of pixel coordinate x in a window starting at `origin`.
  double Hann(double x, int origin) const
  {
    const double t = (x - origin + 0.5) / this->Size;
    return t > 0.0 && t < 1.0 ? 0.5 - 0.5 * std::cos(2.0 * Pi * t) : 0.0;
  }
  double Window(const Vec2& u) const
  {
    return this->Hann(u(0), this->X0) * this->Hann(u(1), this->Y0);
  }
};

/// The random field's plane and window for the camera; "" or what to change.
std::string PlanRandomField(const PsfGeometry& geometry, const Mat3& D, const PsfParams& params,
                            RandomField& field)
{
  const Mat34& P = geometry.P;
  CameraDecomposition camera;
  DecomposeProjection(P, camera);
  const Vec3 forward = camera.R.row(2).transpose();
  int normal = 0;
  for (int a = 1; a < 3; ++a)
  {
    if (std::abs(D.col(a).dot(forward)) > std::abs(D.col(normal).dot(forward)))
    {
      normal = a;
    }
  }
  const int in0 = (normal + 1) % 3, in1 = (normal + 2) % 3;
  // Voxels per pixel along the plane's two axes, from their projected pitch.
  const Vec2 at = Project(P, geometry.Centre);
  const double pitch0 =
    (Project(P, geometry.Centre + D.col(in0) * geometry.Spacing(in0)) - at).norm();
  const double pitch1 =
    (Project(P, geometry.Centre + D.col(in1) * geometry.Spacing(in1)) - at).norm();
  if (!(std::min(pitch0, pitch1) > 1e-3))
  {
    return "the random field's plane is seen edge-on; turn the grid less";
  }
  // The field covers the window (diagonal, so any turn about the ray) and a margin.
  const double reach = std::sqrt(2.0) * 0.5 * params.FieldSize + 8.0;
  const int n0 = std::min(2048, static_cast<int>(std::ceil(2.0 * reach / pitch0)) + 1);
  const int n1 = std::min(2048, static_cast<int>(std::ceil(2.0 * reach / pitch1)) + 1);
  GridGeometry& g = field.Grid;
  g.Dimensions[in0] = n0;
  g.Dimensions[in1] = n1;
  // Empty planes on both sides, as many as around a single voxel: the resampling mirrors
  // indices about the volume's end samples, and a plane next to the end would come back as a
  // ghost two voxels off (a blur along the tilt).
  g.Dimensions[normal] = VoxelBox;
  g.Spacing = geometry.Spacing;
  g.Direction = D;
  Vec3 half;
  half(in0) = 0.5 * (n0 - 1);
  half(in1) = 0.5 * (n1 - 1);
  half(normal) = VoxelBox / 2;
  g.Origin = geometry.Centre - D * geometry.Spacing.cwiseProduct(half);
  field.Normal = normal;
  field.In0 = in0;
  field.In1 = in1;
  field.N0 = n0;
  field.N1 = n1;
  // The window: FieldSize pixels centred on the centre's pixel, Hann-weighted.
  field.Size = params.FieldSize;
  field.X0 = static_cast<int>(std::lround(at(0))) - params.FieldSize / 2;
  field.Y0 = static_cast<int>(std::lround(at(1))) - params.FieldSize / 2;
  return "";
}

/// One random field: its voxels drawn from `rng` into `voxels` (zero elsewhere), and the ideal
/// image's samples in the window (each voxel at its projected point, Hann-weighted) in `ideal`.
void DrawRandomField(const RandomField& field, const Mat34& P, std::mt19937& rng,
                     std::vector<float>& voxels, Scatter& ideal)
{
  const GridGeometry& g = field.Grid;
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  std::fill(voxels.begin(), voxels.end(), 0.0f);
  for (int b = 0; b < field.N1; ++b)
  {
    for (int a = 0; a < field.N0; ++a)
    {
      int index[3];
      index[field.In0] = a;
      index[field.In1] = b;
      index[field.Normal] = VoxelBox / 2;
      const float w = value(rng);
      voxels[index[0] +
             static_cast<std::size_t>(g.Dimensions[0]) *
               (index[1] + static_cast<std::size_t>(g.Dimensions[1]) * index[2])] = w;
      const Vec3 X =
        g.Origin + g.Direction * g.Spacing.cwiseProduct(Vec3(index[0], index[1], index[2]));
      const Vec2 u = Project(P, X);
      const double window = field.Window(u);
      if (window > 0)
      {
        ideal.U.push_back(u(0) - field.X0);
        ideal.V.push_back(u(1) - field.Y0);
        ideal.W.push_back(w * window);
      }
    }
  }
}

/// The MTF of the projection of random fields (thesis 5.5, second experiment) into
/// result.FieldMtf2D and its profiles, on the frequencies f of result.Mtf2D: a plane of random
/// voxels, the grid's plane that faces the camera most. `next(fields done)` returns false to stop.
std::string FieldMtf(const PsfGeometry& geometry, const Mat3& D, const PsfParams& params,
                     const std::vector<double>& f, std::mt19937& rng, PsfResult& result,
                     const std::function<bool(int)>& next)
{
  const Mat34& P = geometry.P;
  const int F = params.FrequencySteps;
  RandomField field;
  std::string problem = PlanRandomField(geometry, D, params, field);
  if (!problem.empty())
  {
    return problem;
  }
  // The transfer H(f) = sum Out conj(Ideal) / sum |Ideal|^2 over the fields (the thesis
  // averages |Out| / |Ideal|, which explodes where a field's spectrum happens to be near zero).
  ComplexMatrix cross = ComplexMatrix::Zero(result.MtfSize, result.MtfSize);
  Eigen::MatrixXd power = Eigen::MatrixXd::Zero(result.MtfSize, result.MtfSize);
  std::vector<float> voxels(VoxelCount(field.Grid));
  std::vector<Vec3> pixels;
  for (int done = 0; done < params.Fields; ++done)
  {
    Scatter ideal, rendered;
    DrawRandomField(field, P, rng, voxels, ideal);
    problem = RenderAdditive(voxels, field.Grid, P, params.Pyramid, pixels);
    if (!problem.empty())
    {
      return problem;
    }
    for (const Vec3& p : pixels)
    {
      const double window = field.Window(Vec2(p(0), p(1)));
      if (window > 0)
      {
        rendered.U.push_back(p(0) - field.X0);
        rendered.V.push_back(p(1) - field.Y0);
        rendered.W.push_back(p(2) * window);
      }
    }
    if (rendered.W.empty() || ideal.W.empty())
    {
      return "the random field does not cover the window";
    }
    const ComplexMatrix out = SampleSpectrum(rendered.U, rendered.V, rendered.W, f);
    const ComplexMatrix spectrum = SampleSpectrum(ideal.U, ideal.V, ideal.W, f);
    cross += out.cwiseProduct(spectrum.conjugate());
    power += spectrum.cwiseAbs2();
    if (!next(done + 1))
    {
      return "stopped";
    }
  }
  const std::complex<double> dc = cross(F, F) / power(F, F);
  result.FieldMtf2D.resize(result.Mtf2D.size());
  for (int r = 0; r < result.MtfSize; ++r)
  {
    for (int q = 0; q < result.MtfSize; ++q)
    {
      result.FieldMtf2D[static_cast<std::size_t>(r) * result.MtfSize + q] =
        std::abs(cross(r, q) / power(r, q) / dc);
    }
  }
  Profiles(result.FieldMtf2D, result.MtfSize, result.FieldMtfU, result.FieldMtfV);
  result.FieldThreeDb[0] = FirstCrossing(result.Frequencies, result.FieldMtfU, ThreeDbAmplitude);
  result.FieldThreeDb[1] = FirstCrossing(result.Frequencies, result.FieldMtfV, ThreeDbAmplitude);
  return "";
}
/// The camera's magnification at the centre: pixels per mm across the ray (the mean of the
/// projected camera u and v axes' lengths).
double Magnification(const PsfGeometry& geometry)
{
  const Mat34& P = geometry.P;
  CameraDecomposition camera;
  DecomposeProjection(P, camera);
  const Vec2 at = Project(P, geometry.Centre);
  const double h = 1e-3;
  return 0.5 / h *
    ((Project(P, geometry.Centre + h * camera.R.row(0).transpose()) - at).norm() +
     (Project(P, geometry.Centre + h * camera.R.row(1).transpose()) - at).norm());
}

/// The MTF from the PSF (result.Mtf2D, its profiles and -3 dB points): the voxels' spectra at
/// their exact offsets, on 2 F + 1 frequencies from -0.5 to 0.5 cycles/pixel, which it returns.
std::vector<double> VoxelMtf(const Scatter& scatter, int F, PsfResult& result)
{
  result.MtfSize = 2 * F + 1;
  std::vector<double> f(result.MtfSize);
  for (int m = 0; m < result.MtfSize; ++m)
  {
    f[m] = (m - F) / (2.0 * F);
  }
  for (int m = F; m < result.MtfSize; ++m)
  {
    result.Frequencies.push_back(f[m]);
  }
  std::vector<double> nu, nv, nw; // the non-zero samples: zeros add nothing to a spectrum
  for (std::size_t q = 0; q < scatter.W.size(); ++q)
  {
    if (scatter.W[q] != 0.0)
    {
      nu.push_back(scatter.U[q]);
      nv.push_back(scatter.V[q]);
      nw.push_back(scatter.W[q]);
    }
  }
  const ComplexMatrix S = SampleSpectrum(nu, nv, nw, f);
  result.Mtf2D.resize(static_cast<std::size_t>(result.MtfSize) * result.MtfSize);
  for (int r = 0; r < result.MtfSize; ++r)
  {
    for (int q = 0; q < result.MtfSize; ++q)
    {
      result.Mtf2D[static_cast<std::size_t>(r) * result.MtfSize + q] =
        std::abs(S(r, q)) / scatter.Total;
    }
  }
  Profiles(result.Mtf2D, result.MtfSize, result.MtfU, result.MtfV);
  result.ThreeDb[0] = FirstCrossing(result.Frequencies, result.MtfU, ThreeDbAmplitude);
  result.ThreeDb[1] = FirstCrossing(result.Frequencies, result.MtfV, ThreeDbAmplitude);
  return f;
}

/// The widths against the angle of a turn about one camera axis, 0 to `angles` - 1 degrees
/// (thesis Fig. 5.6), on top of RotationDegrees. `next(voxels done)` returns false to stop.
std::string SweepWidths(const PsfGeometry& geometry, const PsfParams& params, int angles,
                        std::mt19937& rng, const std::function<bool(int)>& next, PsfResult& result)
{
  for (int angle = 0; angle < angles; ++angle)
  {
    Vec3 rotation = geometry.RotationDegrees;
    rotation(params.SweepAxis) += angle;
    Scatter sweep;
    PsfResult widths;
    int sweepDone = 0;
    const std::string problem = GatherVoxels(
      geometry, PsfGridDirection(geometry.P, rotation), params.Pyramid, params.SweepVoxels, rng,
      sweep, [&]() { return next(angle * params.SweepVoxels + ++sweepDone); });
    if (!problem.empty())
    {
      return problem;
    }
    BinPsf(sweep, params.Oversampling, params.Radius, widths);
    result.SweepAngles.push_back(angle);
    result.SweepU.push_back(widths.Widths[0]);
    result.SweepV.push_back(widths.Widths[1]);
  }
  return "";
}
} // namespace

Mat3 PsfGridDirection(const Mat34& P, const Vec3& rotationDegrees)
{
  CameraDecomposition camera;
  DecomposeProjection(P, camera);
  // Columns of R^T are the camera's u, v and viewing axes in frame coordinates.
  return camera.R.transpose() * Rotation(rotationDegrees);
}

std::string CheckPsf(const PsfGeometry& geometry, const PsfParams& params)
{
  CameraDecomposition camera;
  if (!geometry.P.allFinite() || !DecomposeProjection(geometry.P, camera))
  {
    return "the camera's projection matrix is not finite or is singular";
  }
  if (!geometry.Centre.allFinite())
  {
    return "the centre must be finite";
  }
  Mat34 normalised = geometry.P;
  NormalizeProjection(normalised);
  if (!(ProjectiveDepth(normalised, geometry.Centre) > 0))
  {
    return "the centre lies behind the X-ray source; place the voxels in front of the camera";
  }
  if (!geometry.Spacing.allFinite() || !(geometry.Spacing.minCoeff() > 0))
  {
    return "the voxel spacing must be finite and positive";
  }
  if (!geometry.RotationDegrees.allFinite())
  {
    return "the rotation angles must be finite";
  }
  if (params.Voxels < 1 || params.Voxels > 100000)
  {
    return "the number of voxels must be 1 to 100000";
  }
  if (params.Fields < 0 || params.Fields > 1000)
  {
    return "the number of random fields must be 0 to 1000";
  }
  if (params.FieldSize < 8 || params.FieldSize > 512)
  {
    return "the field window must be 8 to 512 pixels";
  }
  if (params.Oversampling < 1 || params.Oversampling > 16 || params.Radius < 1 ||
      params.Radius > 32)
  {
    return "the oversampling must be 1 to 16 bins per pixel and the radius 1 to 32 pixels";
  }
  if (params.FrequencySteps < 2 || params.FrequencySteps > 256)
  {
    return "the frequency steps must be 2 to 256";
  }
  if (params.SweepAxis < -1 || params.SweepAxis > 2 || params.SweepVoxels < 1 ||
      params.SweepVoxels > 10000)
  {
    return "the sweep axis must be -1 (none), 0, 1 or 2 and its voxels per angle 1 to 10000";
  }
  return "";
}

std::string RenderSingleVoxel(const Mat34& P, const Vec3& centre, const Mat3& direction,
                              const Vec3& spacing, const PyramidParams& params,
                              std::vector<Vec3>& samples)
{
  return RenderVoxelInBox(P, centre, direction, spacing, params,
                          SingleVoxelBox(P, centre, direction, spacing, params), samples);
}

std::string MeasurePsf(const PsfGeometry& geometry, const PsfParams& params, PsfResult& result,
                       const std::function<bool(double)>& progress)
{
  std::string problem = CheckPsf(geometry, params);
  if (!problem.empty())
  {
    return problem;
  }
  result = PsfResult();
  const Mat3 D = PsfGridDirection(geometry.P, geometry.RotationDegrees);
  result.Magnification = Magnification(geometry);
  const int angles = params.SweepAxis >= 0 ? 91 : 0;
  const int work = params.Voxels + params.Fields + angles * params.SweepVoxels;
  const auto advance = [&](int done)
  { return !progress || progress(static_cast<double>(done) / work); };

  // Single voxels at random sub-voxel positions, binned into the 2D PSF.
  std::mt19937 rng(params.Seed);
  Scatter scatter;
  int done = 0;
  problem = GatherVoxels(geometry, D, params.Pyramid, params.Voxels, rng, scatter,
                         [&]() { return advance(++done); });
  if (!problem.empty())
  {
    return problem;
  }
  result.Samples = static_cast<int>(scatter.W.size());
  BinPsf(scatter, params.Oversampling, params.Radius, result);
  for (int a = 0; a < 2; ++a)
  {
    result.CentroidRms[a] = std::sqrt(scatter.CentroidSquares[a] / std::max(1, scatter.Voxels));
    result.CentroidLargest[a] = scatter.CentroidLargest[a];
  }
  result.Scattered.reserve(scatter.W.size());
  for (std::size_t q = 0; q < scatter.W.size(); ++q)
  {
    result.Scattered.emplace_back(scatter.U[q], scatter.V[q], scatter.W[q]);
  }

  // MTF from the PSF, then of random fields, then the widths against a turn.
  const std::vector<double> f = VoxelMtf(scatter, params.FrequencySteps, result);
  if (params.Fields > 0)
  {
    problem = FieldMtf(geometry, D, params, f, rng, result,
                       [&](int fields) { return advance(params.Voxels + fields); });
    if (!problem.empty())
    {
      return problem;
    }
  }
  return SweepWidths(
    geometry, params, angles, rng,
    [&](int swept) { return advance(params.Voxels + params.Fields + swept); }, result);
}
} // namespace af
