/**
 * @file afPelletMatching.h
 * @brief Tells which detected blob is which pellet of a frame model, and verifies it with the
 * projection the labelling implies.
 *
 * The pellets of one view lie on plates (the model's "plate"), each a plane. Minimal hypotheses
 * (afPelletHypotheses.h) put one plate's four corners on four blobs in convex position, in every
 * rotation and direction, and two pellets off that plate on two more blobs; each predicts every
 * pellet of the view, and each prediction takes the nearest free blob. The best hypotheses are
 * verified with the normalised DLT (af::EstimateProjectionDLT) over all their pairs, re-matched
 * within MatchTolerance and re-fitted until the labelling is stable. A labelling whose camera is
 * far from square pixels without skew is dropped: with 6 pellets the DLT has one equation to
 * spare, and wrong labellings are often fitted by a sheared, stretched camera. The labelling with
 * the most pellets matched, then the smallest RMS reprojection residual, wins; mirrored and turned
 * images need nothing special, the DLT fits them.
 *
 * A frame whose pellets are symmetric (the built-in phantom's plates are two aligned squares) is
 * fitted equally well by every labelling its symmetry permutes: a residual cannot tell them apart.
 * Among the labellings whose residual is within AmbiguityTolerance (plus 50 %) of the best and
 * whose camera is as plausible, the one whose camera agrees best with the orientation prior
 * (afOrientationPrior.h) is kept, and EquallyGood says how many there were.
 *
 * Needs: at least one plate with 4 pellets all visible (its basis), pellets on at least two
 * planes, and MinimumMatches (>= 6) pellets found.
 */
#pragma once

#include "afFrameModel.h"
#include "afOrientationPrior.h"
#include "afProjection.h"

#include <string>
#include <vector>

namespace af
{
struct PelletMatchingParams
{
  double MatchTolerance = 2.0;      ///< px: a verified pellet is within this of its blob
  double HypothesisTolerance = 5.0; ///< px: gate for predictions of a minimal hypothesis
  int MinimumMatches = 6;           ///< pellets a labelling needs (>= 6, the DLT's minimum)
  int MaximumCandidates = 14;       ///< strongest blobs tried as basis pellets (all are matched)
  /// Image scale range of the plates, px per frame mm (magnification / pixel spacing); prunes
  /// hypotheses whose quadrilateral is far too large or too small. 0: no pruning.
  double MinimumPixelsPerMm = 0.0;
  double MaximumPixelsPerMm = 0.0;
  double AmbiguityTolerance = 0.1; ///< px: labellings this close (plus 50 %) to the best tie
  /// Largest |fu / fv - 1| + |skew| / fv of a labelling's camera: X-ray detectors have square
  /// pixels, while a wrong labelling of 6 pellets is often fitted by a sheared, stretched camera.
  double MaximumCameraDistortion = 0.25;
  OrientationPrior Prior;
};

struct PelletMatchingResult
{
  std::vector<int> PelletOfBlob;      ///< index into the pellets, -1 for an unmatched blob
  std::vector<int> BlobOfPellet;      ///< index into the blobs, -1 for a pellet not found
  std::vector<double> ResidualOfBlob; ///< px, |P X - blob|; NaN for an unmatched blob
  std::vector<Vec2> Reprojected;      ///< P X of every pellet (found or not), px
  Mat34 P = Mat34::Zero();            ///< the verifying DLT (positive depth, as the DLT gives it)
  int Matched = 0;
  double RmsResidual = 0.0, MaxResidual = 0.0; ///< px, over the matched pellets
  bool Mirrored = false;                       ///< det(P[:, 0:3]) < 0: the image is mirrored
  int EquallyGood = 1;       ///< labellings that fitted as well (symmetric frames)
  bool PriorDecided = false; ///< the orientation prior chose among them
  long long Hypotheses = 0;  ///< minimal hypotheses scored
  std::vector<std::string> Warnings;
};

/// Label the blobs (pixel positions, strongest first) with the pellets of one view. Fails with a
/// message when a blob or pellet position is not finite, the pellets cannot determine a camera
/// (fewer than 6, one plane, no plate with 4), or no labelling reaches MinimumMatches.
bool MatchPellets(const std::vector<Vec2>& blobs, const std::vector<FramePellet>& pellets,
                  const PelletMatchingParams& params, PelletMatchingResult& result,
                  std::string& error);
} // namespace af
