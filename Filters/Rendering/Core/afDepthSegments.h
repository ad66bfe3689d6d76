/**
 * @file afDepthSegments.h
 * @brief A rendering shared out by depth segments: each of N processes marches one run of a
 * pyramid's slices for every ray (RayMarch::MarchSlices), and the segments' images are joined in
 * depth order with the over operator (associative, so the join is the whole ray's image up to
 * rounding). The segments are chosen so that each holds about the same number of samples, from
 * what the last rendering's segments held.
 */
#pragma once

#include <cstddef>
#include <vector>

namespace af
{
/// Where the segments meet, as fractions of the slices counted from the nearest: bounds[0] = 0,
/// bounds[parts] = 1, increasing; segment r runs from bounds[r] to bounds[r + 1].
using SegmentBounds = std::vector<double>;

/// `parts` segments of equal depth.
SegmentBounds EvenSegments(int parts);

/// The slices of segment `part` (0 the nearest) of a pyramid's `slices`: [first, last], nearest
/// last (slice Slices - 1 is the nearest). Every slice is in exactly one segment; a segment may
/// be empty (first > last).
void SegmentSlices(int slices, const SegmentBounds& bounds, int part, int& first, int& last);

/// The bounds for the next rendering, from the samples each segment of the last one held:
/// taking each segment's samples as spread evenly over its depth, the bounds that would have
/// given every segment the same number, moved three quarters of the way there from `bounds`
/// (not all the way: the samples are taken as even within a segment, and the next camera is
/// a little different), and every segment kept at least `least` of the depth. Unchanged when
/// the samples do not say (none, or one not finite).
SegmentBounds BalanceSegments(const SegmentBounds& bounds, const std::vector<double>& samples,
                              double least = 0.02);

/// `farther`, the image of the depth segment just behind `nearer`'s, joined into `nearer` in
/// place (CompositeSegments' arithmetic for two segments).
void JoinBehind(float* nearer, const float* farther, int components, std::size_t pixels);

/// The images of consecutive depth segments of one rendering (`segments`, nearest first, each of
/// `pixels` pixels of `components` floats, as RayMarch::Rows writes them) joined into `out`: the
/// over operator front to back for premultiplied RGBA (C = C_near + (1 - A_near) C_far, the same
/// for A), the sum for Additive's one component. The result is the whole ray's image up to
/// rounding and the early termination of each segment (a transmittance below
/// CompositeParams::TerminationTransmittance). `out` may be none of the segments.
void CompositeSegments(const std::vector<const float*>& segments, int components,
                       std::size_t pixels, float* out);
} // namespace af
