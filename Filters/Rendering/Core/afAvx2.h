/**
 * @file afAvx2.h
 * @brief Whether this processor runs the rendering core's AVX2 kernels (the compositing, the
 * warp's slice resamplers, the Shaded lanes). Each kernel is chosen at run time and has a scalar
 * path that gives the same bits.
 */
#pragma once

#include <cstddef>

namespace af
{
/// The processor's AVX2 support, asked once (false where the compiler cannot build the kernels).
bool ProcessorHasAvx2();

/// Whether the AVX2 kernels can read an array of `count` floats: the processor has AVX2, and the
/// array is there and small enough for their 32-bit gather offsets.
bool VectorKernelsRead(std::size_t count);
} // namespace af
