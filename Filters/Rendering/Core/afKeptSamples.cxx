#include "afKeptSamples.h"

#include <algorithm>

#if defined(__SSE2__)
#define AF_KEPT_SSE 1
#include <immintrin.h>
#endif

namespace af
{
namespace
{
/// Which of a tile's `count` rays live (transmittance T at least `termination`): bit r of the two
/// words for ray r.
void LiveRays(const float* T, int count, float termination, std::uint64_t live[2])
{
  live[0] = live[1] = 0;
  int at = 0;
#ifdef AF_KEPT_SSE
  const __m128 term = _mm_set1_ps(termination);
  for (; at + 4 <= count; at += 4) // four bits of one word: at is a multiple of 4
  {
    const auto bits =
      static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmpge_ps(_mm_loadu_ps(T + at), term)));
    live[at / 64] |= bits << (at % 64);
  }
#endif
  for (; at < count; ++at)
  {
    live[at / 64] |= (T[at] >= termination ? std::uint64_t(1) : 0) << (at % 64);
  }
}
} // namespace

bool KeptSamples::Read(const Tile& tile, int k, const float* T, int count, float termination,
                       std::size_t& cursor, const float*& sampled, std::size_t& entry) const
{
  const Arena& arena = this->Arenas[tile.Arena];
  const int* slices = arena.Slices.data() + tile.First;
  while (cursor < tile.Count && slices[cursor] > k)
  {
    ++cursor;
  }
  if (cursor == tile.Count || slices[cursor] != k)
  {
    return false;
  }
  entry = tile.First + cursor;
  const std::uint64_t* live = arena.Live.data() + 4 * entry;
  std::uint64_t now[2];
  LiveRays(T, count, termination, now);
  if ((now[0] & ~live[0]) != 0 || (now[1] & ~live[1]) != 0)
  {
    return false; // a ray the kept march had finished with lives on here
  }
  sampled = arena.At[entry];
  return true;
}

void StoreSamples(float* into, const float* values, int count)
{
  int at = 0;
#ifdef AF_KEPT_SSE
  for (; at < count && (reinterpret_cast<std::uintptr_t>(into + at) & 15) != 0; ++at)
  {
    into[at] = values[at];
  }
  for (; at + 4 <= count; at += 4)
  {
    _mm_stream_ps(into + at, _mm_loadu_ps(values + at));
  }
#endif
  for (; at < count; ++at)
  {
    into[at] = values[at];
  }
}

float* KeptSamples::Keep(Tile& tile, Arena& arena, int k, const float* T, const float* values,
                         int count, float termination) const
{
  const std::size_t stride = this->Stride(count);
  if (this->Stored.load(std::memory_order_relaxed) + (tile.Count + 1) * stride > this->Limit)
  {
    return nullptr;
  }
  std::uint64_t live[4] = { 0, 0, 0, 0 }; // the lit rays' words follow (Shaded sets them)
  LiveRays(T, count, termination, live);
  float* room = arena.Append(stride);
  StoreSamples(room, values, count);
  arena.Slices.push_back(k);
  arena.Live.insert(arena.Live.end(), live, live + 4);
  arena.At.push_back(room);
  ++tile.Count;
  return room;
}

float* KeptSamples::Arena::Append(std::size_t count)
{
  if (this->Block < this->Blocks.size() && this->Used + count <= BlockFloats)
  {
    float* room = this->Blocks[this->Block].get() + this->Used;
    this->Used += count;
    return room;
  }
  if (this->Block < this->Blocks.size() && this->Used > 0)
  {
    ++this->Block; // this one is full
  }
  if (this->Block == this->Blocks.size())
  {
    this->Blocks.emplace_back(new float[std::max(count, BlockFloats)]);
  }
  this->Used = count;
  return this->Blocks[this->Block].get();
}

void KeptSamples::Arena::Reset()
{
  this->Slices.clear();
  this->Live.clear();
  this->At.clear();
  this->Block = 0;
  this->Used = 0;
}

void KeptSamples::Done(const Tile& tile, int count)
{
  this->Stored.fetch_add(tile.Count * this->Stride(count));
#ifdef AF_KEPT_SSE
  _mm_sfence();
#endif
}

std::size_t KeptSamples::TakeArena()
{
  std::lock_guard<std::mutex> hold(this->Lock);
  if (this->Free.empty())
  {
    return MostArenas;
  }
  const std::size_t arena = this->Free.back();
  this->Free.pop_back();
  return arena;
}

void KeptSamples::ReturnArena(std::size_t arena)
{
  std::lock_guard<std::mutex> hold(this->Lock);
  this->Free.push_back(arena);
}

void KeptSamples::Clear()
{
  std::vector<Tile>().swap(this->Tiles);
  std::vector<Arena>().swap(this->Arenas);
  this->Free.clear();
  std::vector<unsigned char>().swap(this->Empty);
  this->Width = this->Height = 0;
  this->Stored = 0;
}
} // namespace af
