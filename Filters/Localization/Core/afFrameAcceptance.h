/**
 * @file afFrameAcceptance.h
 * @brief When a frame localisation is refused, and which shipped frame model fits instead.
 *
 * A fit of the wrong frame model can leave a small residual: a few sections of a Leksell box read
 * as a BRW localizer fit one orientation of it to 3 mm. The fit is refused unless
 * - every localizer the model names for the modality is found in the slices that cut it under
 *   the fit, but for a few (the larger of 3 and a quarter of them: the slices at the rods' ends,
 *   where the sections merge); for detected sections only (RequireEverySlice), not picked ones;
 * - the used diagonal sections lie within one rod diameter (RMS) of their model positions, and at
 *   least half of the sections assigned are used;
 * - the fitted frame lies within NominalToleranceDegrees of the orientation the model's axis words
 *   give (in patient, LPS, coordinates), when they give one.
 */
#pragma once

#include "afFrameLocalization.h"

#include <string>
#include <vector>

namespace af
{
/// True when the result passes every rule; otherwise false, and `error` names each rule broken,
/// with its numbers, and what to check.
bool CheckLocalization(const FrameModel& model, const std::vector<int>& localizers,
                       const FrameLocalizationParams& params, const FrameLocalizationResult& result,
                       std::string& error);

/// The shipped frame model other than `tried` that localizes the same sections and passes every
/// rule, most sections used first; empty when none does. `params` are those of the refused
/// fit; each model's own localizers for `modality` and nominal orientation replace its own.
std::string SuggestFrameModel(const std::vector<RodPoint>& points, const std::string& modality,
                              const std::string& tried, const FrameLocalizationParams& params);

/// How a message names a shipped frame model ("a Leksell G indicator box").
std::string FrameModelPhrase(const std::string& name);
} // namespace af
