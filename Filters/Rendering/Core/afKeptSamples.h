/**
 * @file afKeptSamples.h
 * @brief The samples a ray march interpolated, kept for the next march of the same rays with
 * another transfer function (afRayMarching.h: RayMarch::KeepSamples, RayMarch::ReadKeptSamples).
 */
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace af
{
/// The samples a march interpolated, kept for the next march of the same rays whose transfer
/// function alone changed (an opacity or colour edit at a still camera): per tile of rays, each
/// slice it sampled, which of its rays were live there, and the samples. The samples depend only
/// on the volume and the rays; which slices and rays were sampled depends on the transfer
/// function (skipped bricks, early termination), so a march reading them samples again where the
/// new one needs what the kept march did not take (RayMarch::ReadKeptSamples).
struct KeptSamples
{
  /// The samples of one Rows() call's tiles, kept where the last march's were (their capacity
  /// stays, so a march of the next view writes memory it has touched before).
  struct Arena
  {
    std::vector<int> Slices; ///< per kept slice of a tile, nearest first
    /// Four words per kept slice: the tile's rays live there (two), and (Shaded) the rays whose
    /// samples it lit (two).
    std::vector<std::uint64_t> Live;
    /// Per kept slice: its samples (rows of i1 - i0), then (Shaded) their light.
    std::vector<const float*> At;
    /// Room for `count` more floats, uninitialised (the march writes them there), in blocks that
    /// stay from march to march (none is moved or freed until Clear).
    float* Append(std::size_t count);
    /// Forgets what it holds, keeping its blocks.
    void Reset();

  private:
    static constexpr std::size_t BlockFloats = std::size_t(1) << 20;
    std::vector<std::unique_ptr<float[]>> Blocks;
    std::size_t Block = 0, Used = 0; ///< the block being filled, and how far
  };

  struct Tile
  {
    int Box[4] = { 0, -1, 0, -1 }; ///< pixels [i0, i1) x [j0, j1) of the pyramid
    std::size_t Arena = 0;         ///< in Arenas
    std::size_t First = 0;         ///< its first kept slice in the arena
    std::size_t Count = 0;         ///< its kept slices
  };
  std::vector<Tile> Tiles; ///< by RayMarch's tile slot
  /// The arenas, each taken by one Rows() call at a time and holding the tiles of every call
  /// that took it (so that their memory, kept for the next view, is about this view's).
  std::vector<Arena> Arenas;
  static constexpr std::size_t MostArenas = 64; ///< Rows() calls that keep samples at once
  /// An arena no running Rows() call holds (MostArenas when none is left), and back.
  std::size_t TakeArena();
  void ReturnArena(std::size_t arena);
  std::vector<unsigned char> Empty; ///< the bricks the kept march took as empty
  int Width = 0, Height = 0;        ///< the pyramid's
  /// Shaded: the light of each sample it lit is kept too (it depends on the volume's gradients
  /// and the lighting, not on the maps), for a march with the same lighting.
  bool Light = false;
  std::vector<double> Lighting; ///< the lighting it was lit by
  /// At most this many samples are kept (a march beyond it keeps its first tiles' only).
  std::size_t Limit = std::size_t(64) << 20;
  std::atomic<std::size_t> Stored{ 0 };
  /// Frees every tile's samples.
  void Clear();

  /// Floats a kept slice of `count` rays holds: the samples, and (Light) their light.
  std::size_t Stride(int count) const
  {
    return static_cast<std::size_t>(count) * (this->Light ? 2 : 1);
  }
  /// Whether the tile's rays live on slice k (transmittance T at least `termination`) were all
  /// live when this march sampled it; if so `sampled` points at those samples and `entry` is the
  /// kept slice in its arena. `cursor` walks the tile's kept slices, nearest first, as a march
  /// does.
  bool Read(const Tile& tile, int k, const float* T, int count, float termination,
            std::size_t& cursor, const float*& sampled, std::size_t& entry) const;
  /// Keeps slice k's samples of a tile (its live rays' are the ones interpolated) in `arena`, and
  /// which rays live there; the kept slice's room (its light, Light, to follow the samples), or
  /// null once this holds all it may (the tiles already done and this one's).
  float* Keep(Tile& tile, Arena& arena, int k, const float* T, const float* values, int count,
              float termination) const;
  /// A tile of `count` rays kept: its samples counted, and those written past the cache in
  /// memory before another thread may read them.
  void Done(const Tile& tile, int count);

private:
  std::mutex Lock;
  std::vector<std::size_t> Free; ///< the arenas no Rows() call holds, the last taken first
  friend class RayMarch;
};

/// `values` (count floats) into `into`, written past the cache: a march reads them from its own
/// buffer, a later march from memory.
void StoreSamples(float* into, const float* values, int count);
} // namespace af
