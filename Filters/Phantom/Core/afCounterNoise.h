/**
 * @file afCounterNoise.h
 * @brief Gaussian noise that depends only on (seed, sample index), never on the thread schedule.
 */
#pragma once

#include <cmath>
#include <cstdint>

namespace af
{
/// SplitMix64 finaliser: a bijective 64-bit mix.
inline std::uint64_t MixBits(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A standard normal deviate for sample `index` of stream `seed` (Box-Muller on two hashed
/// uniforms).
inline double CounterGaussian(std::uint64_t seed, std::uint64_t index)
{
  const std::uint64_t h1 = MixBits(MixBits(seed) ^ (2 * index));
  const std::uint64_t h2 = MixBits(MixBits(seed) ^ (2 * index + 1));
  // 53-bit uniforms in (0, 1] and [0, 1).
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(h2 >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}
} // namespace af
