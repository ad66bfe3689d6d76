/**
 * @file afAffineResample.h
 * @brief Resamples a volume into another grid through an affine map (registration overlay).
 *
 * Output sample (i, j, k) sits at x_out = outputPhysicalFromIndex (i, j, k) (mm); it takes the
 * input's value at x_in = inputFromOutput x_out, that is at the continuous input index
 * u = inputIndexFromPhysical x_in. The whole chain is one affine map u = A (i, j, k, 1), composed
 * once in double precision so that large origins cancel before the spacing divides them (see
 * InputIndexFromOutputIndex).
 *
 * Kernels are the tensor products of afResample.h's: Nearest, Linear, CubicBSpline (the input
 * must be the B-spline coefficients, i.e. BSplinePrefilterAxis run along all three axes) and
 * CatmullRom. Indices beyond the ends are mirrored about the end samples, as everywhere in
 * afResample. With the cell convention a voxel covers half a spacing on each side of its centre:
 * a sample farther than that from the outermost centres is outside and gets the fill value.
 */
#pragma once

#include "afResample.h"
#include "afVolumeResampling.h"

#include <cstddef>
#include <string>

namespace af
{
/// The affine map from an output index to the continuous input index, for inputFromOutput (mm to
/// mm). The translation is composed in physical space first (inputFromOutput's image of the output
/// origin minus the input origin), so origins of 1e5 mm lose no accuracy.
Mat4 InputIndexFromOutputIndex(const GridGeometry& inputGrid, const GridGeometry& outputGrid,
                               const Mat4& inputFromOutput);

/// "" when the matrix is a finite, invertible affine map (last row 0 0 0 1), else what to fix;
/// `what` names the matrix in the message ("the transform").
std::string CheckAffine(const Mat4& affine, const std::string& what);

/// Inverse of an affine 4x4 that CheckAffine accepts: [A^-1, -A^-1 t; 0 0 0 1].
Mat4 InvertAffine(const Mat4& affine);

/// "" when ResampleAffine can run, else what to fix: each grid needs dimensions >= 1, finite
/// positive spacing, a finite origin and an invertible direction; the matrix must be a finite,
/// invertible affine map (last row 0 0 0 1); the kernel one of Nearest, Linear, CubicBSpline,
/// CatmullRom.
std::string CheckAffineResample(const GridGeometry& inputGrid, const GridGeometry& outputGrid,
                                const Mat4& inputFromOutput, Kernel kernel);

/// Resample `input` (x fastest, grid inputGrid) at the output grid's sample centres mapped by
/// inputFromOutput (physical mm -> physical mm, any invertible affine 4x4): output voxels
/// [begin, end) in linear index order. Kernel Nearest, Linear, CubicBSpline (input must then be
/// the B-spline coefficients: run BSplinePrefilterAxis along all 3 axes first) or CatmullRom
/// (LanczosSinc is refused by CheckAffineResample). Samples outside the input (beyond half a voxel
/// from the outermost centres) get `fill`. Each voxel is computed from its own index, so the result
/// does not depend on how [0, count) is split. Call CheckAffineResample first.
void ResampleAffine(const float* input, const GridGeometry& inputGrid,
                    const GridGeometry& outputGrid, const Mat4& inputFromOutput, Kernel kernel,
                    float fill, std::size_t begin, std::size_t end, float* output);

/// The same with the map from output index to continuous input index given directly (any affine
/// map, e.g. one slice of a perspective pyramid): output voxel (i, j, k) takes the input at
/// u = indexMap (i, j, k, 1). Only the output's dimensions matter. Same kernels and fill rule.
void ResampleIndexMap(const float* input, const GridGeometry& inputGrid,
                      const std::array<int, 3>& outputDimensions, const Mat4& indexMap,
                      Kernel kernel, float fill, std::size_t begin, std::size_t end, float* output);

/// One sample of ResampleIndexMap: the input at continuous index u, as ResampleIndexMap computes
/// the output voxel whose u this is (the same value, bit for bit), without its per-call set-up.
float ResampleAt(const float* input, const GridGeometry& inputGrid, Kernel kernel, const double u[3],
                 float fill);

/// Number of voxels of a grid.
std::size_t VoxelCount(const GridGeometry& grid);
} // namespace af
