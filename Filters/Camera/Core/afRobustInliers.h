/**
 * @file afRobustInliers.h
 * @brief The robust search of CalibrateCamera (afCameraCalibration.h): the largest set of markers
 * that one camera explains within the inlier threshold. Internal to the afCamera core.
 */
#pragma once

#include "afCameraCalibration.h"

#include <string>
#include <vector>

namespace af
{
/// The largest set of markers that one camera of the requested model explains within the inlier
/// threshold: every set that leaves out at most two markers is refined (the fit itself, not a
/// minimal sample, decides; a 6-marker DLT has too little redundancy to expose an outlier), and
/// for many markers 6-marker DLT samples (RANSAC) propose the sets. False, with `error` saying
/// what to check, when no 6 markers agree.
bool RobustInliers(const std::vector<Vec3>& frame, const std::vector<Vec2>& pixels,
                   const CameraFitOptions& options, std::vector<int>& best, std::string& error);
} // namespace af
