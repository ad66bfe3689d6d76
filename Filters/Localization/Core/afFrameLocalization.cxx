#include "afFrameLocalization.h"
#include "afFrameAcceptance.h"
#include "afLocalizerAssignment.h"
#include "afText.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

namespace af
{
namespace
{
double DistanceToLine(const Vec3& p, const FrameRod& rod)
{
  const Vec3 u = (rod.End - rod.Start).normalized();
  const Vec3 d = p - rod.Start;
  return (d - d.dot(u) * u).norm();
}
} // namespace

double ParallelRodDistance(const FrameLocalizer& l)
{
  return DistanceToLine(l.Rods[2].Start, l.Rods[0]);
}

std::vector<int> SlicesCuttingLocalizer(const FrameLocalizer& l, const Mat4& scannerFromFrame,
                                        const SliceStack& stack, double margin, double separation)
{
  std::vector<int> slices;
  const Mat3 indexFromScanner = stack.ScannerFromIndex.inverse();
  for (int k = 0; k < stack.Dimensions[2]; ++k)
  {
    bool cut = true;
    std::vector<Vec3> crossings;
    for (const FrameRod& rod : l.Rods)
    {
      // The rod's index coordinates are linear along it: find where its k equals the slice's.
      const Vec3 a =
        indexFromScanner * (TransformPoint(scannerFromFrame, rod.Start) - stack.Origin);
      const Vec3 b = indexFromScanner * (TransformPoint(scannerFromFrame, rod.End) - stack.Origin);
      const double length = (rod.End - rod.Start).norm();
      if (std::abs(b.z() - a.z()) < 1e-9)
      {
        cut = false;
        break;
      }
      const double t = (k - a.z()) / (b.z() - a.z());
      const Vec3 x = a + t * (b - a);
      cut = t * length >= margin && (1.0 - t) * length >= margin && x.x() >= 0 && x.y() >= 0 &&
        x.x() <= stack.Dimensions[0] - 1 && x.y() <= stack.Dimensions[1] - 1;
      if (!cut)
      {
        break;
      }
      crossings.push_back(stack.ScannerFromIndex * x);
    }
    if (cut &&
        ((crossings[1] - crossings[0]).norm() < separation ||
         (crossings[2] - crossings[1]).norm() < separation))
    {
      cut = false;
    }
    if (cut)
    {
      slices.push_back(k);
    }
  }
  return slices;
}

namespace
{
/// The localizers to look for, checked against the model and the parameters.
bool CheckInputs(const std::vector<RodPoint>& points, const FrameModel& model,
                 const FrameLocalizationParams& p, std::vector<int>& localizers, std::string& error)
{
  localizers = p.Localizers;
  if (localizers.empty())
  {
    for (std::size_t i = 0; i < model.Localizers.size(); ++i)
    {
      localizers.push_back(static_cast<int>(i));
    }
  }
  for (int l : localizers)
  {
    if (l < 0 || l >= static_cast<int>(model.Localizers.size()))
    {
      error = "localizer index " + std::to_string(l) + " is not in the frame model";
      return false;
    }
  }
  if (localizers.empty())
  {
    error = "frame model \"" + model.Name +
      "\" has no N-localizers for this modality; pick a model with localizers";
    return false;
  }
  if (!(p.CollinearityTolerance > 0) || !(p.SliceSpacing > 0) || !(p.MaxObliquityDegrees > 0) ||
      !(p.MaxObliquityDegrees < 80) || !(p.OutlierFactor > 0) || !(p.AssignmentTolerance > 0))
  {
    error =
      "collinearity tolerance, slice spacing, outlier factor and assignment tolerance must be "
      "positive, the obliquity between 0 and 80 degrees";
    return false;
  }
  for (const RodPoint& point : points)
  {
    if (!point.Scanner.allFinite())
    {
      error = "a rod section has a non-finite position; check the volume's origin and spacing";
      return false;
    }
  }
  if (points.empty())
  {
    error = "no rod sections were found in any slice";
    return false;
  }
  return true;
}

/// Collinear triples spaced like some localizer, in every slice.
bool FindSliceTriples(const std::vector<RodPoint>& points, const FrameModel& model,
                      const std::vector<int>& localizers, const FrameLocalizationParams& p,
                      std::vector<Triple>& triples, std::string& error)
{
  double minWidth = std::numeric_limits<double>::infinity(), maxWidth = 0.0;
  for (int l : localizers)
  {
    minWidth = std::min(minWidth, ParallelRodDistance(model.Localizers[l]));
    maxWidth = std::max(maxWidth, ParallelRodDistance(model.Localizers[l]));
  }
  const double tol = p.CollinearityTolerance;
  const double cosObliquity = std::cos(Radians(p.MaxObliquityDegrees));
  std::map<int, std::vector<int>> bySlice;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    bySlice[points[i].Slice].push_back(static_cast<int>(i));
  }
  triples.clear();
  for (const auto& slice : bySlice)
  {
    const auto found = FindTriples(points, slice.second, 0.97 * minWidth - 2 * tol,
                                   maxWidth / cosObliquity + 2 * tol, tol);
    triples.insert(triples.end(), found.begin(), found.end());
  }
  if (triples.empty())
  {
    error = "found " + std::to_string(points.size()) + " rod sections in " +
      std::to_string(bySlice.size()) +
      " slices, but no three collinear ones spaced like the "
      "localizers of frame model \"" +
      model.Name + "\" (" + Fixed(minWidth, 1) + " to " + Fixed(maxWidth, 1) +
      " mm between parallel rods); check the frame model and that the slices cut the localizer "
      "plates";
    return false;
  }
  return true;
}

/// The sections of the chosen reading, in slice order, all used to start with.
void CollectSections(const std::vector<RodPoint>& points, const FrameModel& model,
                     const std::vector<Candidate>& candidates, const std::vector<Track>& tracks,
                     const Hypothesis& chosen, FrameLocalizationResult& result)
{
  for (int ci : chosen.Candidates)
  {
    const Candidate& c = candidates[ci];
    const FrameLocalizer& loc = model.Localizers[c.Localizer];
    for (const Triple& tr : tracks[c.Track].Triples)
    {
      NSection s;
      s.Slice = tr.Slice;
      s.Track = c.Track;
      s.Localizer = c.Localizer;
      s.Points =
        c.Flip ? std::array<int, 3>{ tr.B, tr.M, tr.A } : std::array<int, 3>{ tr.A, tr.M, tr.B };
      s.Ratio = c.Flip ? 1.0 - tr.Ratio : tr.Ratio;
      s.Scanner = points[tr.M].Scanner;
      s.Frame = DiagonalPoint(loc, s.Ratio);
      s.Used = true;
      result.Sections.push_back(s);
      for (int r = 0; r < 3; ++r)
      {
        result.PointLocalizer[s.Points[r]] = c.Localizer;
        result.PointRod[s.Points[r]] = r;
      }
      ++result.SectionsPerLocalizer[c.Localizer];
    }
  }
  std::sort(result.Sections.begin(), result.Sections.end(),
            [](const NSection& x, const NSection& y)
            { return x.Slice != y.Slice ? x.Slice < y.Slice : x.Localizer < y.Localizer; });
}

/// Fit with the requested model until the used set stops changing: a section is used when its
/// parallel-rod sections lie on their rods (radius plus the collinearity tolerance) and, with
/// outlier rejection, its diagonal residual is within OutlierFactor robust sigmas.
bool FitSections(const std::vector<RodPoint>& points, const FrameModel& model,
                 const FrameLocalizationParams& p, FrameLocalizationResult& result,
                 LandmarkRegistration& fit, std::string& error)
{
  const std::size_t minimum = p.Model == TransformModel::Affine ? 4 : 3;
  std::vector<NSection> previous;
  for (int iteration = 0; iteration < 20; ++iteration)
  {
    std::vector<Vec3> scanner, frame;
    for (const NSection& s : result.Sections)
    {
      if (s.Used)
      {
        scanner.push_back(s.Scanner);
        frame.push_back(s.Frame);
      }
    }
    std::string why;
    LandmarkRegistration next;
    if (!RegisterLandmarks(scanner, frame, p.Model, next, why))
    {
      if (iteration == 0)
      {
        error =
          "the frame fit failed: " + why + " (the sections found span too little of the frame)";
        return false;
      }
      // The sections left span too little: keep the last fit; the checks say what went wrong.
      result.Sections = previous;
      break;
    }
    fit = next;
    std::vector<double> used;
    for (NSection& s : result.Sections)
    {
      const FrameLocalizer& loc = model.Localizers[s.Localizer];
      s.Residual = (TransformPoint(fit.FixedFromMoving, s.Scanner) - s.Frame).norm();
      s.RodDistance = 0.0;
      for (int r : { 0, 2 })
      {
        const Vec3 x = TransformPoint(fit.FixedFromMoving, points[s.Points[r]].Scanner);
        s.RodDistance = std::max(s.RodDistance, DistanceToLine(x, loc.Rods[r]));
      }
      if (s.Used)
      {
        used.push_back(s.Residual);
      }
    }
    double limit = std::numeric_limits<double>::infinity();
    if (p.RejectOutliers)
    {
      std::nth_element(used.begin(), used.begin() + used.size() / 2, used.end());
      // The median of a 3D Gaussian residual's length is 1.538 sigma.
      const double sigma = used[used.size() / 2] / 1.538;
      limit = std::max(p.OutlierFactor * sigma, 0.02);
    }
    const auto onRod = [&](const NSection& s)
    {
      return s.RodDistance <=
        0.5 * model.Localizers[s.Localizer].RodDiameter + p.CollinearityTolerance;
    };
    const std::size_t keep =
      std::count_if(result.Sections.begin(), result.Sections.end(),
                    [&](const NSection& s) { return onRod(s) && s.Residual <= limit; });
    if (keep < minimum)
    {
      break;
    }
    bool changed = false;
    previous = result.Sections;
    for (NSection& s : result.Sections)
    {
      s.OffRod = !onRod(s);
      s.Outlier = !s.OffRod && s.Residual > limit;
      const bool use = !s.OffRod && !s.Outlier;
      changed = changed || use != s.Used;
      s.Used = use;
    }
    if (!changed)
    {
      break;
    }
  }
  result.FrameFromScanner = fit.FixedFromMoving;
  result.Scale = fit.Scale;
  return true;
}

/// Residuals of the used sections: the diagonal ones, and the parallel-rod ones' distances.
void SummariseResiduals(const std::vector<RodPoint>& points, const FrameModel& model,
                        FrameLocalizationResult& result)
{
  double sum = 0.0, rodSum = 0.0;
  int rodCount = 0;
  std::map<int, int> usedBySlice;
  result.UsedPerLocalizer.assign(model.Localizers.size(), 0);
  for (const NSection& s : result.Sections)
  {
    if (!s.Used)
    {
      ++(s.OffRod ? result.OffRod : result.Outliers);
      continue;
    }
    ++result.SectionsUsed;
    ++result.UsedPerLocalizer[s.Localizer];
    sum += s.Residual * s.Residual;
    result.MaxResidual = std::max(result.MaxResidual, s.Residual);
    const FrameLocalizer& loc = model.Localizers[s.Localizer];
    for (int r : { 0, 2 })
    {
      const double d = DistanceToLine(
        TransformPoint(result.FrameFromScanner, points[s.Points[r]].Scanner), loc.Rods[r]);
      rodSum += d * d;
      ++rodCount;
    }
    ++usedBySlice[s.Slice];
  }
  result.RmsResidual = std::sqrt(sum / std::max(1, result.SectionsUsed));
  result.RodRms = std::sqrt(rodSum / std::max(1, rodCount));
  result.SlicesUsed = static_cast<int>(usedBySlice.size());
}

/// Which localizers were missed: in slices that cut them, or only because no slice cuts them.
void CountLocalizerSlices(const FrameModel& model, const std::vector<int>& localizers,
                          const FrameLocalizationParams& p, FrameLocalizationResult& result)
{
  result.ExpectedPerLocalizer.assign(model.Localizers.size(), -1);
  for (int l : localizers)
  {
    const int found = result.SectionsPerLocalizer[l];
    const std::string name = "localizer \"" + model.Localizers[l].Name + "\"";
    if (!p.HasStack)
    {
      if (found == 0)
      {
        result.Warnings.push_back(name + " was not found in any slice");
      }
      continue;
    }
    const FrameLocalizer& loc = model.Localizers[l];
    const double pixel =
      std::max(p.Stack.ScannerFromIndex.col(0).norm(), p.Stack.ScannerFromIndex.col(1).norm());
    const std::vector<int> cutting = SlicesCuttingLocalizer(
      loc, result.FrameFromScanner.inverse(), p.Stack, std::max(loc.RodDiameter, p.SliceSpacing),
      2.0 * loc.RodDiameter + pixel);
    const int expected = static_cast<int>(cutting.size());
    result.ExpectedPerLocalizer[l] = expected;
    if (found > 0 && found < expected * 9 / 10)
    {
      result.Warnings.push_back(name + " was found in only " + std::to_string(found) + " of the " +
                                std::to_string(expected) + " slices that cut it");
    }
  }
}

/// Each slice's own fit, where three or more used sections allow one.
void FitSlices(FrameLocalizationResult& result)
{
  const Mat4& global = result.FrameFromScanner;
  const Mat3 globalRotation = NearestRotation(global);
  std::map<int, SliceLocalization> slices;
  std::map<int, std::vector<const NSection*>> usedBySlice;
  for (const NSection& s : result.Sections)
  {
    SliceLocalization& sl = slices[s.Slice];
    sl.Slice = s.Slice;
    ++sl.Sections;
    if (s.Used)
    {
      usedBySlice[s.Slice].push_back(&s);
    }
  }
  for (auto& entry : slices)
  {
    SliceLocalization& sl = entry.second;
    const auto it = usedBySlice.find(sl.Slice);
    if (it != usedBySlice.end())
    {
      std::vector<Vec3> scanner, frame;
      double sq = 0.0;
      for (const NSection* s : it->second)
      {
        scanner.push_back(s->Scanner);
        frame.push_back(s->Frame);
        sq += s->Residual * s->Residual;
      }
      sl.Used = static_cast<int>(scanner.size());
      sl.Rms = std::sqrt(sq / sl.Used);
      LandmarkRegistration own;
      std::string ignored;
      if (scanner.size() >= 3 &&
          RegisterLandmarks(scanner, frame, TransformModel::Rigid, own, ignored))
      {
        Vec3 centre = Vec3::Zero();
        for (const Vec3& x : scanner)
        {
          centre += x / static_cast<double>(scanner.size());
        }
        sl.HasTransform = true;
        sl.FrameFromScanner = own.FixedFromMoving;
        sl.DeviationMm =
          (TransformPoint(own.FixedFromMoving, centre) - TransformPoint(global, centre)).norm();
        sl.DeviationDegrees =
          RotationAngleBetween(own.FixedFromMoving.topLeftCorner<3, 3>(), globalRotation);
      }
    }
    result.Slices.push_back(sl);
  }
}
} // namespace

bool LocalizeFrame(const std::vector<RodPoint>& points, const FrameModel& model,
                   const FrameLocalizationParams& p, FrameLocalizationResult& result,
                   std::string& error)
{
  result = FrameLocalizationResult();
  result.PointLocalizer.assign(points.size(), -1);
  result.PointRod.assign(points.size(), -1);
  result.SectionsPerLocalizer.assign(model.Localizers.size(), 0);

  // Find the N sections of every slice and link them across slices.
  std::vector<int> localizers;
  std::vector<Triple> triples;
  if (!CheckInputs(points, model, p, localizers, error) ||
      !FindSliceTriples(points, model, localizers, p, triples, error))
  {
    return false;
  }
  const std::vector<Track> tracks =
    LinkTracks(points, triples, p.SliceSpacing, p.MaxObliquityDegrees);
  if (tracks.size() < 2)
  {
    error = "found the sections of only one N-localizer (in " +
      std::to_string(tracks[0].Triples.size()) +
      " slices); at least two localizers are needed: "
      "check that the volume covers two localizer plates";
    return false;
  }

  // Tell which track is which localizer.
  const std::vector<Candidate> candidates = ReadTracks(points, tracks, model, localizers, p);
  double bestPairRms = 0.0;
  std::vector<Hypothesis> hypotheses = GrowHypotheses(candidates, tracks, p, bestPairRms);
  if (hypotheses.empty())
  {
    error = "the N-localizer sections do not fit frame model \"" + model.Name + "\"";
    if (std::isfinite(bestPairRms))
    {
      error += " (best fit of two localizers: " + Fixed(bestPairRms) + " mm RMS, tolerance " +
        Fixed(p.AssignmentTolerance) + " mm)";
    }
    error += "; check the frame model, or that the slices cut at least two localizers";
    return false;
  }
  const Hypothesis& chosen = ChooseHypothesis(hypotheses, p, result.Ambiguous, result.Warnings);

  // Fit the transform to the chosen sections and report how well it explains them.
  CollectSections(points, model, candidates, tracks, chosen, result);
  LandmarkRegistration fit;
  if (!FitSections(points, model, p, result, fit, error))
  {
    return false;
  }
  SummariseResiduals(points, model, result);
  CountLocalizerSlices(model, localizers, p, result);
  FitSlices(result);

  // Refuse a fit that the sections or the model's own words contradict.
  return CheckLocalization(model, localizers, p, result, error);
}
} // namespace af
