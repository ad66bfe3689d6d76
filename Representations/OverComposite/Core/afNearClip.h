/**
 * @file afNearClip.h
 * @brief The perspective pyramid of what a view camera sees of a volume in front of its near
 * clipping plane: the "Over Composite" representation's plan for a camera beside or inside the
 * volume.
 *
 * A Perspective Pyramid models a volume wholly in front of the X-ray source (af::PlanPyramid
 * refuses one that reaches behind it). A render view's camera may stand anywhere: ParaView's first
 * view, a camera flown into the head. The view then shows, as ParaView's own volume mappers do,
 * the part of the volume at depth >= the near clipping plane's depth z_n (mm along the view
 * direction): the box of the volume (its cell corners, or its outer sample centres) cut by the
 * plane depth = z_n is a convex polytope whose vertices are the box corners at depth >= z_n and
 * the points where its twelve edges cross the plane. The pyramid then runs from z_n to the
 * farthest corner, over the pixels the polytope's vertices project onto (a convex polytope's
 * projection is bounded by that of its vertices).
 *
 * When every corner lies at depth >= z_n the plan is af::PlanPyramid's, unchanged.
 *
 * @warning A cut pyramid is not antialiased, and an automatic pixel step (0) is 1 for it: a
 * camera inside or beside the volume sees its voxels at many pixels each, where neither acts.
 */
#pragma once

#include "afPerspectivePyramid.h"

#include <string>

namespace af
{
/// What the near plane leaves of a volume.
enum class NearClipPart
{
  Whole,   ///< every corner in front of the plane: af::PlanPyramid's pyramid
  Cut,     ///< the plane cuts the volume: the pyramid of the part in front of it
  Nothing  ///< nothing of the volume in front of the plane and inside the image: nothing to draw
};

/// Plan the pyramid of the part of `volume` at depth >= nearDepth (mm, > 0) under the view camera
/// P (not mirrored: depth = P's normalised last row times [X; 1]). "" or what to fix (a bad grid,
/// P, image size, slice spacing, pixel step or near depth, too many slices); `part` says which
/// case it was. With NearClipPart::Nothing the pyramid is empty and "" is returned.
std::string PlanNearClippedPyramid(const GridGeometry& volume, const Mat34& P,
                                   const PyramidParams& params, double nearDepth,
                                   PyramidGeometry& pyramid, NearClipPart& part);
} // namespace af
