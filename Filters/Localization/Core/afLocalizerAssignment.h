/**
 * @file afLocalizerAssignment.h
 * @brief Which track is which localizer: readings of the tracks, grown from pairs and chosen by
 * their fit (internal to Frame Localization).
 *
 * A track is read as every localizer its length allows, in both directions (end a on the first
 * rod or on the second). Every pair of readings of two tracks as two different localizers starts a
 * hypothesis whose rigid (or similarity) fit takes in the other tracks that fit it. The hypothesis
 * with the most sections, then the smallest residual, wins; symmetric readings that fit as well
 * are settled by the model's nominal orientation.
 */
#pragma once

#include "afFrameLocalization.h"
#include "afLocalizerTracks.h"

#include <string>
#include <vector>

namespace af
{
/// One way to read a track: as localizer `Localizer`, with end a on the first rod (Flip false)
/// or on the second (Flip true).
struct Candidate
{
  int Track = -1;
  int Localizer = -1;
  bool Flip = false;
  std::vector<Vec3> Scanner, Frame;
};

struct Hypothesis
{
  std::vector<int> Candidates;
  LandmarkRegistration Fit;
  int Sections = 0;
};

/// The frame point of the diagonal at fraction s from the first rod's start.
Vec3 DiagonalPoint(const FrameLocalizer& localizer, double s);

/// Every reading of every track as a localizer of `localizers` its median length allows.
std::vector<Candidate> ReadTracks(const std::vector<RodPoint>& points,
                                  const std::vector<Track>& tracks, const FrameModel& model,
                                  const std::vector<int>& localizers,
                                  const FrameLocalizationParams& p);

/// Hypotheses grown from every pair of readings that fits within the assignment tolerance;
/// `bestPairRms` is the smallest pair residual seen (for the message when none fits).
std::vector<Hypothesis> GrowHypotheses(const std::vector<Candidate>& candidates,
                                       const std::vector<Track>& tracks,
                                       const FrameLocalizationParams& p, double& bestPairRms);

/// The best hypothesis; `ambiguous` when other orientations fit as well, with a warning when the
/// nominal orientation does not single one out.
const Hypothesis& ChooseHypothesis(std::vector<Hypothesis>& hypotheses,
                                   const FrameLocalizationParams& p, bool& ambiguous,
                                   std::vector<std::string>& warnings);

/// Rotation nearest to the linear part of an affine map.
Mat3 NearestRotation(const Mat4& m);
} // namespace af
