/**
 * @file afCubicSlices.h
 * @brief The pyramid's slice resampler for the two cubic kernels (the cubic B-spline on its
 * prefiltered coefficients, Catmull-Rom) in single precision. A sample whose 64 taps all lie
 * inside the volume reads them as 16 rows of four neighbouring voxels; eight samples at a time
 * with AVX2 where the processor has it, or a scalar path that gives the same bits. The thin shell
 * between (mirrored taps, the half-voxel border, the fill outside) goes through the general
 * resampler, so the result there is its own.
 */
#pragma once

#include "afGridGeometry.h"
#include "afResample.h"
#include "afRigidTransform.h"

#include <array>

namespace af
{
/// One slice of sliceDims[0] x sliceDims[1] samples at the volume's continuous index
/// map * (i, j, 0, 1) with `kernel` (CubicBSpline, whose samples must be the prefiltered
/// coefficients, or CatmullRom) into slice (x fastest). `vector` asks for the AVX2 path, taken
/// where ProcessorHasAvx2() says so. The interior's weights and sums are in single precision (the
/// general resampler sums in double: the two differ by float rounding, about 1e-7 of the values).
void ResampleSliceCubic(const float* samples, const GridGeometry& volume,
                        const std::array<int, 3>& sliceDims, const Mat4& map, Kernel kernel,
                        float fill, bool vector, float* slice);
} // namespace af
