#include "afPelletMatching.h"

#include "afCameraCalibration.h"
#include "afPelletHypotheses.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace af
{
namespace
{
/// At most this many of the best minimal hypotheses are verified with the DLT.
constexpr std::size_t MaximumVerified = 256;
/// Cameras whose distortion is within this of the most plausible one are as plausible.
constexpr double DistortionTie = 0.05;

struct Labelling
{
  std::vector<int> BlobOfPellet;
  Mat34 P = Mat34::Zero();
  int Matched = 0;
  double Rms = 0.0, Max = 0.0;
};

/// Verify a labelling: DLT over its pairs, re-match every pellet within the tolerance, repeat until
/// the labelling is stable. False when it falls below the minimum or the DLT fails.
bool Verify(const std::vector<Vec2>& blobs, const std::vector<FramePellet>& pellets,
            const PelletMatchingParams& p, std::vector<int> blobOfPellet, Labelling& out)
{
  const std::size_t n = pellets.size();
  for (int iteration = 0; iteration < 10; ++iteration)
  {
    std::vector<Vec3> frame;
    std::vector<Vec2> pixels;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (blobOfPellet[i] >= 0)
      {
        frame.push_back(pellets[i].Position);
        pixels.push_back(blobs[blobOfPellet[i]]);
      }
    }
    Mat34 P;
    std::string error;
    if (static_cast<int>(frame.size()) < p.MinimumMatches ||
        !EstimateProjectionDLT(frame, pixels, P, error))
    {
      return false;
    }
    std::vector<Vec2> predicted(n);
    std::vector<bool> predictable(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      predictable[i] = ProjectiveDepth(P, pellets[i].Position) > 0;
      predicted[i] = Project(P, pellets[i].Position);
    }
    std::vector<int> next(n, -1);
    std::vector<char> used(blobs.size(), 0);
    AssignNearest(predicted, predictable, blobs, p.MatchTolerance, next, used);
    if (next != blobOfPellet)
    {
      blobOfPellet = next;
      continue;
    }
    out.BlobOfPellet = next;
    out.P = P;
    out.Matched = 0;
    out.Max = 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (next[i] >= 0)
      {
        const double r = (predicted[i] - blobs[next[i]]).norm();
        ++out.Matched;
        sum += r * r;
        out.Max = std::max(out.Max, r);
      }
    }
    out.Rms = std::sqrt(sum / std::max(1, out.Matched));
    return out.Matched >= p.MinimumMatches;
  }
  return false;
}

/// The first blob or pellet whose position is not finite, and what to fix, or "". The
/// hypotheses and the verification would pass over it or fail with a misleading message.
std::string NonFinitePosition(const std::vector<Vec2>& blobs,
                              const std::vector<FramePellet>& pellets)
{
  std::ostringstream msg;
  for (std::size_t b = 0; b < blobs.size(); ++b)
  {
    if (!blobs[b].allFinite())
    {
      msg << "blob " << b << " is at (" << blobs[b].x() << ", " << blobs[b].y()
          << ") px; blob positions must be finite: drop the blobs with NaN or infinite coordinates";
      return msg.str();
    }
  }
  for (const FramePellet& pellet : pellets)
  {
    const Vec3& X = pellet.Position;
    if (!X.allFinite())
    {
      msg << "pellet \"" << pellet.Label << "\" of the frame model is at (" << X.x() << ", "
          << X.y() << ", " << X.z()
          << ") mm; pellet positions must be finite: correct the frame model";
      return msg.str();
    }
  }
  return msg.str();
}

/// What is wrong with the parameters or the input, or "".
std::string CheckMatchingInput(const std::vector<Vec2>& blobs,
                               const std::vector<FramePellet>& pellets,
                               const PelletMatchingParams& p)
{
  const std::size_t n = pellets.size();
  std::ostringstream msg;
  if (p.MinimumMatches < 6)
  {
    msg << "MinimumMatches must be at least 6 (a projective camera has 11 degrees of freedom), got "
        << p.MinimumMatches;
  }
  else if (!(p.MatchTolerance > 0) || !(p.HypothesisTolerance > 0) || p.MaximumCandidates < 4 ||
           !(p.AmbiguityTolerance >= 0) || !(p.MaximumCameraDistortion > 0))
  {
    msg << "MatchTolerance, HypothesisTolerance and MaximumCameraDistortion must be positive, "
           "MaximumCandidates at least 4 and AmbiguityTolerance at least 0";
  }
  else if (n < static_cast<std::size_t>(p.MinimumMatches))
  {
    msg << "the view has " << n << " pellets in the frame model; a camera needs at least "
        << p.MinimumMatches;
  }
  else if (blobs.size() < static_cast<std::size_t>(p.MinimumMatches))
  {
    msg << "only " << blobs.size() << " blobs were found, fewer than the " << p.MinimumMatches
        << " pellets a camera needs";
  }
  else
  {
    msg << NonFinitePosition(blobs, pellets);
  }
  return msg.str();
}

/// Minimal hypotheses with each plate as the basis; `scored` counts the hypotheses scored.
HypothesisSet Hypothesise(const std::vector<Vec2>& blobs, const std::vector<FramePellet>& pellets,
                          const std::vector<PlateBasis>& plates, const PelletMatchingParams& p,
                          long long& scored, int& bestCount)
{
  HypothesisSearch search;
  search.Gate = p.HypothesisTolerance;
  search.Candidates = p.MaximumCandidates;
  search.MinimumMatches = p.MinimumMatches;
  search.MinimumPixelsPerMm = p.MinimumPixelsPerMm;
  search.MaximumPixelsPerMm = p.MaximumPixelsPerMm;
  HypothesisSet hypotheses;
  for (const PlateBasis& plate : plates)
  {
    scored += EnumerateHypotheses(blobs, pellets, plate, search, hypotheses, bestCount);
  }
  return hypotheses;
}

using VerifiedLabellings = std::map<std::vector<int>, Labelling>;

/// Verify the best hypotheses with the DLT over all their pairs; keep those whose camera is
/// plausible.
VerifiedLabellings VerifyBest(const std::vector<Vec2>& blobs,
                              const std::vector<FramePellet>& pellets,
                              const PelletMatchingParams& p, const HypothesisSet& hypotheses,
                              int bestCount)
{
  std::vector<std::pair<std::vector<int>, HypothesisScore>> ranked;
  for (const auto& h : hypotheses)
  {
    if (h.second.Matched + 1 >= bestCount)
    {
      ranked.push_back(h);
    }
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b)
            {
              return a.second.Matched != b.second.Matched
                ? a.second.Matched > b.second.Matched
                : a.second.SquaredError < b.second.SquaredError;
            });
  ranked.resize(std::min(ranked.size(), MaximumVerified));
  VerifiedLabellings verified;
  for (const auto& h : ranked)
  {
    Labelling l;
    if (Verify(blobs, pellets, p, h.first, l) && CameraDistortion(l.P) <= p.MaximumCameraDistortion)
    {
      verified.emplace(l.BlobOfPellet, l);
    }
  }
  return verified;
}

/// A labelling as good as the best, and the distortion of its camera.
using Candidate = std::pair<const Labelling*, double>;

/// The labellings as good as the best (most pellets, then the smallest residual) and, in
/// `plausible`, the least distortion of their cameras.
std::vector<Candidate> EquallyGood(const VerifiedLabellings& verified,
                                   const PelletMatchingParams& p, double& plausible)
{
  int most = 0;
  for (const auto& v : verified)
  {
    most = std::max(most, v.second.Matched);
  }
  double least = std::numeric_limits<double>::infinity();
  for (const auto& v : verified)
  {
    if (v.second.Matched == most)
    {
      least = std::min(least, v.second.Rms);
    }
  }
  // Equally good: as many pellets, a residual as small and a camera as plausible. The prior
  // chooses among them.
  std::vector<Candidate> equal;
  plausible = std::numeric_limits<double>::infinity();
  for (const auto& v : verified)
  {
    const Labelling& l = v.second;
    if (l.Matched == most && l.Rms <= 1.5 * least + p.AmbiguityTolerance)
    {
      equal.push_back({ &l, CameraDistortion(l.P) });
      plausible = std::min(plausible, equal.back().second);
    }
  }
  return equal;
}

/// Among the candidates whose camera is as plausible as the most plausible, the one the prior
/// agrees with most (without a prior, the smallest residual); `ties` counts them.
const Labelling* ChooseByPrior(const std::vector<Candidate>& equal, double plausible,
                               const std::vector<FramePellet>& pellets,
                               const PelletMatchingParams& p, int& ties)
{
  const std::size_t n = pellets.size();
  Vec3 centre = Vec3::Zero();
  for (const FramePellet& pellet : pellets)
  {
    centre += pellet.Position / static_cast<double>(n);
  }
  const Labelling* chosen = nullptr;
  ties = 0;
  double bestAgreement = -std::numeric_limits<double>::infinity();
  for (const auto& e : equal)
  {
    if (e.second > plausible + DistortionTie)
    {
      continue;
    }
    ++ties;
    const Labelling& l = *e.first;
    const double agreement =
      p.Prior.Valid ? PriorAgreement(p.Prior, OrientationOf(l.P, centre)) : -l.Rms;
    if (!chosen || agreement > bestAgreement)
    {
      chosen = &l;
      bestAgreement = agreement;
    }
  }
  return chosen;
}

std::string TieWarning(int ties, bool prior)
{
  std::ostringstream w;
  w << ties << " labellings of the pellets fit equally well (the frame's pellets are symmetric); ";
  if (prior)
  {
    w << "the one whose camera agrees with the orientation prior was kept";
  }
  else
  {
    w << "the labels are one of them, chosen by the smallest residual: give an orientation prior";
  }
  return w.str();
}

/// The chosen labelling, its camera and the residual of each blob.
void WriteResult(const Labelling& chosen, const std::vector<Vec2>& blobs,
                 const std::vector<FramePellet>& pellets, PelletMatchingResult& result)
{
  const std::size_t n = pellets.size();
  result.BlobOfPellet = chosen.BlobOfPellet;
  result.PelletOfBlob.assign(blobs.size(), -1);
  result.ResidualOfBlob.assign(blobs.size(), std::numeric_limits<double>::quiet_NaN());
  result.P = chosen.P;
  result.Matched = chosen.Matched;
  result.RmsResidual = chosen.Rms;
  result.MaxResidual = chosen.Max;
  result.Mirrored = chosen.P.leftCols<3>().determinant() < 0;
  result.Reprojected.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    result.Reprojected[i] = Project(chosen.P, pellets[i].Position);
    const int b = chosen.BlobOfPellet[i];
    if (b >= 0)
    {
      result.PelletOfBlob[b] = static_cast<int>(i);
      result.ResidualOfBlob[b] = (result.Reprojected[i] - blobs[b]).norm();
    }
  }
}
} // namespace

bool MatchPellets(const std::vector<Vec2>& blobs, const std::vector<FramePellet>& pellets,
                  const PelletMatchingParams& p, PelletMatchingResult& result, std::string& error)
{
  result = PelletMatchingResult();
  const std::size_t n = pellets.size();
  const std::string problem = CheckMatchingInput(blobs, pellets, p);
  if (!problem.empty())
  {
    error = problem;
    return false;
  }
  const std::vector<PlateBasis> plates = FindPlateBases(pellets);
  if (plates.empty())
  {
    error = "no plate of the view has 4 pellets in one plane; the matching needs one";
    return false;
  }

  int bestCount = 0;
  const HypothesisSet hypotheses =
    Hypothesise(blobs, pellets, plates, p, result.Hypotheses, bestCount);
  std::ostringstream msg;
  if (hypotheses.empty())
  {
    msg << "no labelling of the " << blobs.size() << " blobs matches " << p.MinimumMatches
        << " or more of the view's " << n << " pellets within " << p.HypothesisTolerance
        << " px; check the frame model and the view, or that " << p.MinimumMatches
        << " pellets, all 4 of one plate among them, are in the image";
    error = msg.str();
    return false;
  }

  const VerifiedLabellings verified = VerifyBest(blobs, pellets, p, hypotheses, bestCount);
  if (verified.empty())
  {
    msg << "no labelling kept " << p.MinimumMatches << " pellets within " << p.MatchTolerance
        << " px of a plausible projection fitted to them (square pixels within "
        << p.MaximumCameraDistortion
        << "); check the frame model and the view, or raise MatchTolerance";
    error = msg.str();
    return false;
  }

  // Most pellets, then the smallest residual; the prior chooses among the equally good.
  double plausible = 0.0;
  const std::vector<Candidate> equal = EquallyGood(verified, p, plausible);
  int ties = 0;
  const Labelling* chosen = ChooseByPrior(equal, plausible, pellets, p, ties);
  if (!chosen)
  {
    // Only residuals that are not numbers leave none: the input checks above should catch them.
    error = "no verified labelling has a finite residual; check that the blob positions and the "
            "frame model's pellet positions are finite";
    return false;
  }
  result.EquallyGood = ties;
  result.PriorDecided = ties > 1 && p.Prior.Valid;
  if (ties > 1)
  {
    result.Warnings.push_back(TieWarning(ties, p.Prior.Valid));
  }
  WriteResult(*chosen, blobs, pellets, result);
  return true;
}
} // namespace af
