/**
 * @file afFieldNames.h
 * @brief The names of the field-data arrays and table columns AngioFusion's outputs carry between
 * filters (public: scripts and state files read them). A name is written here once; code says
 * af::field::ProjectionMatrix, never the string.
 */
#pragma once

namespace af
{
namespace field
{
/// A camera: its 3x4 projection matrix (frame mm to detector pixels, row-major) and the detector
/// size (width, height, pixels).
constexpr const char* ProjectionMatrix = "ProjectionMatrix";
constexpr const char* ImageSize = "ImageSize";
constexpr const char* ViewName = "ViewName";
constexpr const char* SourcePosition = "SourcePosition";

/// A perspective pyramid (afPyramidGeometry.h): detector pixels per pyramid pixel, its slices'
/// depths (mm, far to near) and spacing, how it was antialiased and warped.
constexpr const char* PixelStep = "PixelStep";
constexpr const char* PyramidDepths = "PyramidDepths";
constexpr const char* PyramidSliceSpacing = "PyramidSliceSpacing";
constexpr const char* AntialiasingSigma = "AntialiasingSigma";
constexpr const char* FeatherSigma = "FeatherSigma";
constexpr const char* Supersampling = "Supersampling";
constexpr const char* PixelTent = "PixelTent";
constexpr const char* PyramidInterpolation = "PyramidInterpolation";
/// The grid of the volume a pyramid was warped from (afGridGeometry.h's 18-number record) and where
/// that volume ends (0: its voxels' faces, 1: its outer sample centres).
constexpr const char* VolumeGrid = "VolumeGrid";
constexpr const char* VolumeEdges = "VolumeEdges";
} // namespace field
} // namespace af
