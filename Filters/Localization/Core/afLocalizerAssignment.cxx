#include "afLocalizerAssignment.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace af
{
namespace
{
bool Fit(const std::vector<Candidate>& candidates, const std::vector<int>& chosen,
         TransformModel model, LandmarkRegistration& fit)
{
  std::vector<Vec3> scanner, frame;
  for (int c : chosen)
  {
    scanner.insert(scanner.end(), candidates[c].Scanner.begin(), candidates[c].Scanner.end());
    frame.insert(frame.end(), candidates[c].Frame.begin(), candidates[c].Frame.end());
  }
  std::string ignored;
  return RegisterLandmarks(scanner, frame, model, fit, ignored);
}

double CandidateRms(const Candidate& c, const Mat4& frameFromScanner)
{
  double sum = 0.0;
  for (std::size_t i = 0; i < c.Scanner.size(); ++i)
  {
    sum += (TransformPoint(frameFromScanner, c.Scanner[i]) - c.Frame[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(c.Scanner.size()));
}

/// Add to h, track by track, the reading that fits its transform best within the tolerance.
void GrowHypothesis(Hypothesis& h, const std::vector<Candidate>& candidates,
                    const std::vector<Track>& tracks, const FrameLocalizationParams& p,
                    TransformModel assignModel)
{
  for (int t = 0; t < static_cast<int>(tracks.size()); ++t)
  {
    const auto inUse = [&](auto pred)
    {
      return std::any_of(h.Candidates.begin(), h.Candidates.end(),
                         [&](int c) { return pred(candidates[c]); });
    };
    if (inUse([&](const Candidate& c) { return c.Track == t; }))
    {
      continue;
    }
    int best = -1;
    double bestRms = p.AssignmentTolerance;
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      const Candidate& z = candidates[c];
      // A localizer may take several tracks (one broken by a gap), never two in one slice.
      if (z.Track != t ||
          inUse([&](const Candidate& u)
                { return u.Localizer == z.Localizer && SharesSlice(tracks[u.Track], tracks[t]); }))
      {
        continue;
      }
      const double rms = CandidateRms(z, h.Fit.FixedFromMoving);
      if (rms <= bestRms)
      {
        bestRms = rms;
        best = static_cast<int>(c);
      }
    }
    if (best >= 0)
    {
      h.Candidates.push_back(best);
      Fit(candidates, h.Candidates, assignModel, h.Fit);
    }
  }
  for (int c : h.Candidates)
  {
    h.Sections += static_cast<int>(candidates[c].Scanner.size());
  }
}
} // namespace

Vec3 DiagonalPoint(const FrameLocalizer& l, double s)
{
  return l.Rods[1].Start + s * (l.Rods[1].End - l.Rods[1].Start);
}

Mat3 NearestRotation(const Mat4& m)
{
  const Eigen::JacobiSVD<Mat3> svd(m.topLeftCorner<3, 3>(),
                                   Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

std::vector<Candidate> ReadTracks(const std::vector<RodPoint>& points,
                                  const std::vector<Track>& tracks, const FrameModel& model,
                                  const std::vector<int>& localizers,
                                  const FrameLocalizationParams& p)
{
  const double tol = p.CollinearityTolerance;
  const double cosObliquity = std::cos(Radians(p.MaxObliquityDegrees));
  std::vector<Candidate> candidates;
  for (std::size_t t = 0; t < tracks.size(); ++t)
  {
    std::vector<double> lengths;
    for (const Triple& tr : tracks[t].Triples)
    {
      lengths.push_back(tr.Length);
    }
    std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
    const double length = lengths[lengths.size() / 2];
    for (int l : localizers)
    {
      const FrameLocalizer& loc = model.Localizers[l];
      const double w = ParallelRodDistance(loc);
      if (length < 0.97 * w - 2 * tol || length > w / cosObliquity + 2 * tol)
      {
        continue;
      }
      for (bool flip : { false, true })
      {
        Candidate c;
        c.Track = static_cast<int>(t);
        c.Localizer = l;
        c.Flip = flip;
        for (const Triple& tr : tracks[t].Triples)
        {
          c.Scanner.push_back(points[tr.M].Scanner);
          c.Frame.push_back(DiagonalPoint(loc, flip ? 1.0 - tr.Ratio : tr.Ratio));
        }
        candidates.push_back(std::move(c));
      }
    }
  }
  return candidates;
}

std::vector<Hypothesis> GrowHypotheses(const std::vector<Candidate>& candidates,
                                       const std::vector<Track>& tracks,
                                       const FrameLocalizationParams& p, double& bestPairRms)
{
  // Start from every pair of tracks read as two different localizers; grow each fitting pair by
  // the other tracks that fit it.
  const TransformModel assignModel =
    p.Model == TransformModel::Rigid ? TransformModel::Rigid : TransformModel::Similarity;
  const int maxTracks = std::min<int>(static_cast<int>(tracks.size()), 10);
  std::vector<Hypothesis> hypotheses;
  bestPairRms = std::numeric_limits<double>::infinity();
  for (std::size_t c1 = 0; c1 < candidates.size(); ++c1)
  {
    for (std::size_t c2 = c1 + 1; c2 < candidates.size(); ++c2)
    {
      const Candidate& x = candidates[c1];
      const Candidate& y = candidates[c2];
      if (x.Track >= maxTracks || y.Track >= maxTracks || x.Track == y.Track ||
          x.Localizer == y.Localizer || x.Scanner.size() + y.Scanner.size() < 3)
      {
        continue;
      }
      // A pair inside a reading already grown would grow into the same reading again.
      if (std::any_of(hypotheses.begin(), hypotheses.end(),
                      [&](const Hypothesis& g)
                      {
                        const auto has = [&](std::size_t c)
                        {
                          return std::find(g.Candidates.begin(), g.Candidates.end(),
                                           static_cast<int>(c)) != g.Candidates.end();
                        };
                        return has(c1) && has(c2);
                      }))
      {
        continue;
      }
      Hypothesis h;
      h.Candidates = { static_cast<int>(c1), static_cast<int>(c2) };
      if (!Fit(candidates, h.Candidates, assignModel, h.Fit))
      {
        continue;
      }
      bestPairRms = std::min(bestPairRms, h.Fit.FreRms);
      if (h.Fit.FreRms > p.AssignmentTolerance)
      {
        continue;
      }
      GrowHypothesis(h, candidates, tracks, p, assignModel);
      hypotheses.push_back(std::move(h));
    }
  }
  return hypotheses;
}

const Hypothesis& ChooseHypothesis(std::vector<Hypothesis>& hypotheses,
                                   const FrameLocalizationParams& p, bool& ambiguous,
                                   std::vector<std::string>& warnings)
{
  // The hypothesis with the most sections, then the smallest residual; a different orientation
  // fitting as well means a symmetric frame seen through too few localizers.
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const Hypothesis& x, const Hypothesis& y) {
              return x.Sections != y.Sections ? x.Sections > y.Sections
                                              : x.Fit.FreRms < y.Fit.FreRms;
            });
  const Hypothesis* chosen = &hypotheses[0];
  ambiguous = false;
  // Distinct orientations among the equally good readings (pairs reach the same one often).
  std::vector<const Hypothesis*> rivals;
  for (const Hypothesis& h : hypotheses)
  {
    if (h.Sections != chosen->Sections ||
        h.Fit.FreRms > std::max(2.0 * chosen->Fit.FreRms, chosen->Fit.FreRms + 0.5))
    {
      continue;
    }
    const Mat3 rotation = NearestRotation(h.Fit.FixedFromMoving);
    if (std::none_of(rivals.begin(), rivals.end(),
                     [&](const Hypothesis* r) {
                       return RotationAngleBetween(NearestRotation(r->Fit.FixedFromMoving),
                                                   rotation) < 10.0;
                     }))
    {
      rivals.push_back(&h);
    }
  }
  if (rivals.size() < 2)
  {
    return *chosen;
  }
  // In patient (LPS) coordinates the frame's orientation is known to tens of degrees, so the
  // nominal orientation settles the symmetric readings when exactly one lies near it.
  ambiguous = true;
  int near = 0;
  if (p.HasNominal)
  {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Hypothesis* h : rivals)
    {
      const double angle =
        RotationAngleBetween(NearestRotation(h->Fit.FixedFromMoving), p.NominalFrameFromScanner);
      near += angle < NominalToleranceDegrees ? 1 : 0;
      if (angle < nearest)
      {
        nearest = angle;
        chosen = h;
      }
    }
  }
  if (near != 1)
  {
    warnings.push_back(
      "the localizers found fit the frame model in " + std::to_string(rivals.size()) +
      " orientations (a symmetric frame, or too few localizers) and the model's nominal "
      "orientation does not single one out; kept the " +
      std::string(p.HasNominal ? "one nearest the nominal orientation" : "best fit") +
      ": check the result or add the missing localizers");
  }
  return *chosen;
}
} // namespace af
