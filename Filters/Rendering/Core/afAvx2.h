/**
 * @file afAvx2.h
 * @brief Whether this processor runs the rendering core's AVX2 kernels (the compositing, the
 * warp's slice resamplers, the Shaded lanes). Each kernel is chosen at run time and has a scalar
 * path that gives the same bits.
 */
#pragma once

namespace af
{
/// The processor's AVX2 support, asked once (false where the compiler cannot build the kernels).
bool ProcessorHasAvx2();
} // namespace af
