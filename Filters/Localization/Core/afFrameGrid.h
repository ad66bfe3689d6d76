/**
 * @file afFrameGrid.h
 * @brief The grid of a localised volume in frame mm: the scanner grid moved by frameFromScanner
 * (its samples unchanged), or a grid along the frame axes that covers the model's localizers.
 */
#pragma once

#include "afFrameModel.h"
#include "afGridGeometry.h"

namespace af
{
/// The scanner grid in frame coordinates: the same samples, origin frameFromScanner * origin,
/// index axes frameFromIndex = frameFromScanner's 3x3 * scannerFromIndex split into a spacing
/// (column lengths, mm) and a unit direction. An affine fit's scale and shear land in the
/// spacing and the direction, which is then not a rotation.
GridGeometry FrameGridOf(const GridGeometry& scannerGrid, const Mat4& frameFromScanner);

/// The voxel size (mm) of the frame-axes grid: `outputSpacing` when positive, else the smallest
/// spacing of the input.
double FrameAxesVoxel(double outputSpacing, const Vec3& inputSpacing);

/// The grid along the frame axes, `voxel` mm cubes, that covers the model's localizer rods with a
/// 10 mm margin. It depends on the model only, so it is known before any rod is found.
GridGeometry FrameAxesGrid(const FrameModel& model, double voxel);
} // namespace af
