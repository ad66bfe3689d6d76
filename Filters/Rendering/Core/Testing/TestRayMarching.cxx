// The fused path against its oracle, the materialised pyramid composited by the core: the same
// image on the same settings, whatever the bricks skipped, the rows' split or the camera.
#include "PyramidScenes.h"
#include "afDepthSegments.h"
#include "afRayMarching.h"
#include "afVolumeGradients.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace
{
using af::Vec3;

/// A head-like volume: air (-1000) around an ellipsoid of soft tissue (40 +- noise) with a shell
/// of bone (1000) and a few bright vessels, on a turned, offset grid of unequal spacing.
struct Head
{
  af::GridGeometry Grid;
  std::vector<float> Voxels;
};

Head MakeHead(unsigned seed, const Vec3& origin = Vec3(-60, -70, -50))
{
  Head h;
  h.Grid.Dimensions = { 57, 63, 41 };
  h.Grid.Origin = origin;
  h.Grid.Spacing = Vec3(2.1, 2.2, 2.5);
  h.Grid.Direction = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 10.0f);
  const Vec3 centre = aftest::PointOf(h.Grid, Vec3(28, 31, 20));
  h.Voxels.resize(af::VoxelCount(h.Grid));
  std::size_t n = 0;
  for (int k = 0; k < h.Grid.Dimensions[2]; ++k)
    for (int j = 0; j < h.Grid.Dimensions[1]; ++j)
      for (int i = 0; i < h.Grid.Dimensions[0]; ++i)
      {
        const Vec3 d = aftest::PointOf(h.Grid, Vec3(i, j, k)) - centre;
        const double r =
          std::sqrt(d.x() * d.x() / 2500 + d.y() * d.y() / 3600 + d.z() * d.z() / 1900);
        float v = -1000.0f;
        if (r < 0.9)
          v = 40.0f + noise(rng);
        else if (r < 1.0)
          v = 1000.0f + noise(rng);
        if (r < 0.9 && std::abs(d.x() - 0.5 * d.y()) < 3.0)
          v = 300.0f;
        h.Voxels[n++] = v;
      }
  return h;
}

/// A head's own gradients, and its brick map holding them too (what a Shaded march reads).
struct LitBricks
{
  std::vector<float> Gradients;
  af::BrickMap Bricks;
};

LitBricks Lit(const Head& head)
{
  LitBricks lit;
  lit.Gradients.resize(3 * af::VoxelCount(head.Grid));
  af::VolumeGradients(head.Voxels.data(), head.Grid, 0, head.Grid.Dimensions[2],
                      lit.Gradients.data());
  lit.Bricks = af::BuildBrickMap(head.Voxels.data(), head.Grid);
  af::AddBrickedGradients(lit.Bricks, lit.Gradients.data(), head.Grid);
  return lit;
}

/// CT-like classification: air transparent, soft tissue faint, vessels and bone bright.
af::CompositeParams CtParams(af::CompositeMode mode)
{
  af::CompositeParams p;
  p.Mode = mode;
  const int entries = 64;
  p.Table.Minimum = -1000;
  p.Table.Maximum = 1200;
  for (int e = 0; e < entries; ++e)
  {
    const double s = -1000 + 2200.0 * e / (entries - 1);
    const float a = s < -200 ? 0.0f : s < 200 ? 0.02f : s < 600 ? 0.3f : 0.8f;
    p.Table.Opacity.push_back(a);
    p.Table.Colour.insert(p.Table.Colour.end(),
                          { float(e) / entries, 0.5f, 1.0f - float(e) / entries });
  }
  p.Table.UnitDistance = 2.0;
  return p;
}

std::vector<float> March(const Head& head, const af::PyramidGeometry& pyramid,
                         const af::PyramidParams& pp, const af::CompositeParams& p, int splits = 1,
                         double* emptyShare = nullptr, bool vector = true,
                         const std::vector<float>* gradients = nullptr)
{
  EXPECT_EQ(af::CheckMarch(pyramid, pp, p), "");
  EXPECT_EQ(af::CheckComposite(p), "");
  af::BrickMap bricks = af::BuildBrickMap(head.Voxels.data(), head.Grid);
  if (gradients)
  {
    af::AddBrickedGradients(bricks, gradients->data(), head.Grid);
  }
  const af::CompositeTables tables = af::PrepareComposite(p);
  af::RayMarch march(head.Voxels.data(), head.Grid, bricks, pyramid, pp, p, tables);
  march.UseVectorKernel(vector);
  if (emptyShare)
  {
    *emptyShare = march.EmptyBrickShare();
  }
  std::vector<float> image(static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() *
                           af::CompositeComponents(p.Mode));
  const int h = pyramid.Height();
  for (int s = 0; s < splits; ++s)
  {
    march.Rows(s * h / splits, (s + 1) * h / splits, image.data());
  }
  return image;
}

double LargestDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
  {
    worst = std::max(worst, static_cast<double>(std::abs(a[i] - b[i])));
  }
  return worst;
}

af::PyramidParams Unfiltered(float fill)
{
  af::PyramidParams pp = aftest::Params();
  pp.Antialiasing = af::Antialias::Off;
  pp.Fill = fill;
  return pp;
}

struct Case
{
  Vec3 Towards, Down;
  double Distance;
};

const Case Cases[] = {
  { Vec3(0, 0, 1), Vec3(0, 1, 0), 750.0 },     // along an axis of the frame
  { Vec3(1, 0.3, 0.2), Vec3(0, 0, 1), 400.0 }, // oblique, wide cone
  { Vec3(-0.2, 1, -0.7), Vec3(1, 0, 0), 1500.0 },
};
} // namespace

TEST(RayMarching, EqualsTheMaterialisedPyramidForColourOpacityAndOpacityOnly)
{
  const Head head = MakeHead(3);
  for (const Case& c : Cases)
  {
    const af::Mat34 P = aftest::Camera(Vec3(0, 0, 0), c.Towards, c.Down, c.Distance);
    for (af::CompositeMode mode :
         { af::CompositeMode::ColourOpacity, af::CompositeMode::OpacityOnly })
    {
      const af::PyramidParams pp = Unfiltered(-1000.0f);
      const aftest::Scene scene = aftest::Pyramid(head.Voxels, head.Grid, P, pp);
      const af::CompositeParams p = CtParams(mode);
      const std::vector<float> expected = aftest::Render(scene.Samples, scene.Pyramid, p);
      double empty = 0.0;
      const std::vector<float> marched = March(head, scene.Pyramid, pp, p, 1, &empty);
      EXPECT_LT(LargestDifference(marched, expected), 1e-6) << af::CompositeModeName(mode);
      // The air around the head is skipped by whole bricks.
      EXPECT_GT(empty, 0.2);
      const float peak = *std::max_element(expected.begin(), expected.end());
      EXPECT_GT(peak, 0.5f); // the scene is not empty
    }
  }
}

TEST(RayMarching, EqualsTheMaterialisedPyramidWhenTheFillIsVisibleOrTheVolumeEndsAtItsCentres)
{
  const Head head = MakeHead(4, Vec3(1.0e4, -2.0e4, 3.0e3)); // far from the origin
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  const af::Mat34 P = aftest::Camera(target, Vec3(0.3, -1, 0.4), Vec3(0, 0, 1), 600.0);
  for (bool outer : { false, true })
  {
    // A fill the table shows (soft tissue): every slice of every ray counts.
    af::PyramidParams pp = Unfiltered(40.0f);
    pp.EndAtOuterSamples = outer;
    const aftest::Scene scene = aftest::Pyramid(head.Voxels, head.Grid, P, pp);
    const af::CompositeParams p = CtParams(af::CompositeMode::ColourOpacity);
    const std::vector<float> expected = aftest::Render(scene.Samples, scene.Pyramid, p);
    EXPECT_LT(LargestDifference(March(head, scene.Pyramid, pp, p), expected), 1e-6);
  }
}

TEST(RayMarching, EqualsTheMaterialisedPyramidForTheAdditiveRadiograph)
{
  const Head head = MakeHead(5);
  const af::Mat34 P = aftest::Camera(Vec3(0, 0, 0), Vec3(1, 0.3, 0.2), Vec3(0, 0, 1), 500.0);
  const af::PyramidParams pp = Unfiltered(-1000.0f);
  const aftest::Scene scene = aftest::Pyramid(head.Voxels, head.Grid, P, pp);
  af::CompositeParams p;
  p.Mode = af::CompositeMode::Additive;
  p.AdditiveOffset = 1000.0;
  for (bool alone : { false, true })
  {
    // Every sample, or the volume alone (its grid given).
    p.AdditiveVolume = alone ? head.Grid : af::GridGeometry();
    const std::vector<float> expected = aftest::Render(scene.Samples, scene.Pyramid, p);
    const std::vector<float> marched = March(head, scene.Pyramid, pp, p);
    const float peak = *std::max_element(expected.begin(), expected.end());
    EXPECT_GT(peak, 1e4f);
    EXPECT_LT(LargestDifference(marched, expected), 1e-6 * peak);
  }
  // Voxels with no value (a NaN block): both paths leave the samples they make out of the sum,
  // every pixel stays finite, and the same radiograph.
  Head holed = head;
  for (std::size_t n = 0; n < holed.Voxels.size(); n += 53)
  {
    holed.Voxels[n] = std::numeric_limits<float>::quiet_NaN();
  }
  const aftest::Scene holes = aftest::Pyramid(holed.Voxels, holed.Grid, P, pp);
  const std::vector<float> expected = aftest::Render(holes.Samples, holes.Pyramid, p);
  const std::vector<float> marched = March(holed, holes.Pyramid, pp, p);
  EXPECT_TRUE(std::all_of(marched.begin(), marched.end(), [](float v) { return std::isfinite(v); }));
  const float peak = *std::max_element(expected.begin(), expected.end());
  EXPECT_GT(peak, 1e4f);
  EXPECT_LT(LargestDifference(marched, expected), 1e-6 * peak);
}

TEST(RayMarching, GivesTheSameImageForAnySplitOfTheRowsAndAPixelStep)
{
  const Head head = MakeHead(6);
  const af::Mat34 P = aftest::Camera(Vec3(0, 0, 0), Vec3(-0.2, 1, -0.7), Vec3(1, 0, 0), 900.0);
  af::PyramidParams pp = Unfiltered(-1000.0f);
  pp.PixelStep = 3;
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(head.Grid, P, pp, pyramid), "");
  ASSERT_EQ(pyramid.PixelStep, 3);
  const af::CompositeParams p = CtParams(af::CompositeMode::ColourOpacity);
  const std::vector<float> one = March(head, pyramid, pp, p, 1);
  for (int splits : { 2, 7 })
  {
    EXPECT_EQ(LargestDifference(March(head, pyramid, pp, p, splits), one), 0.0);
  }
  const std::vector<float> expected =
    aftest::Render(aftest::Build(head.Voxels, head.Grid, pyramid, pp), pyramid, p);
  EXPECT_LT(LargestDifference(one, expected), 1e-6);
}

TEST(RayMarching, GivesTheSameImageWithTheVectorAndTheScalarKernel)
{
  const Head head = MakeHead(10, Vec3(-3.0e3, 2.0e3, 500.0));
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  const af::Mat34 P = aftest::Camera(target, Vec3(0.4, 0.2, 1), Vec3(0, 1, 0), 650.0);
  const af::PyramidParams pp = Unfiltered(-1000.0f);
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(head.Grid, P, pp, pyramid), "");
  for (af::CompositeMode mode :
       { af::CompositeMode::ColourOpacity, af::CompositeMode::OpacityOnly })
  {
    const af::CompositeParams p = CtParams(mode);
    const std::vector<float> vector = March(head, pyramid, pp, p, 3, nullptr, true);
    const std::vector<float> scalar = March(head, pyramid, pp, p, 3, nullptr, false);
    EXPECT_EQ(LargestDifference(vector, scalar), 0.0) << af::CompositeModeName(mode);
  }
  // Shaded, its gradients read from the bricks by the vector kernel or the scalar one.
  std::vector<float> gradients(3 * af::VoxelCount(head.Grid));
  af::VolumeGradients(head.Voxels.data(), head.Grid, 0, head.Grid.Dimensions[2], gradients.data());
  af::CompositeParams p = CtParams(af::CompositeMode::Shaded);
  p.SourceGradient = gradients.data();
  p.SourceGrid = head.Grid;
  p.Specular = 0.4;
  const std::vector<float> vector = March(head, pyramid, pp, p, 3, nullptr, true, &gradients);
  const std::vector<float> scalar = March(head, pyramid, pp, p, 3, nullptr, false, &gradients);
  EXPECT_EQ(LargestDifference(vector, scalar), 0.0) << "Shaded";
  EXPECT_GT(*std::max_element(vector.begin(), vector.end()), 0.3f);
}

TEST(RayMarching, SkipsNothingItShouldNotWhenTheTableHasATransparentGap)
{
  // Visible air and bone, transparent soft tissue between: bricks inside the head are empty only
  // where no tap reaches the bone, and the image is still the pyramid's.
  const Head head = MakeHead(7);
  const af::Mat34 P = aftest::Camera(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0), 750.0);
  const af::PyramidParams pp = Unfiltered(-1000.0f);
  const aftest::Scene scene = aftest::Pyramid(head.Voxels, head.Grid, P, pp);
  af::CompositeParams p = CtParams(af::CompositeMode::ColourOpacity);
  for (int e = 0; e < p.Table.Entries(); ++e)
  {
    const double s = -1000 + 2200.0 * e / (p.Table.Entries() - 1);
    p.Table.Opacity[e] = s < -900 ? 0.001f : s < 700 ? 0.0f : 0.9f;
  }
  const std::vector<float> expected = aftest::Render(scene.Samples, scene.Pyramid, p);
  EXPECT_LT(LargestDifference(March(head, scene.Pyramid, pp, p), expected), 1e-6);
}

TEST(RayMarching, EqualsTheMaterialisedPyramidForShadingWithTheVolumesGradients)
{
  const Head head = MakeHead(11, Vec3(500.0, -800.0, 300.0));
  std::vector<float> gradients(3 * af::VoxelCount(head.Grid));
  af::VolumeGradients(head.Voxels.data(), head.Grid, 0, head.Grid.Dimensions[2], gradients.data());
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  for (const Case& c : Cases)
  {
    const af::Mat34 P = aftest::Camera(target, c.Towards, c.Down, c.Distance);
    const af::PyramidParams pp = Unfiltered(-1000.0f);
    const aftest::Scene scene = aftest::Pyramid(head.Voxels, head.Grid, P, pp);
    af::CompositeParams p = CtParams(af::CompositeMode::Shaded);
    p.SourceGradient = gradients.data();
    p.SourceGrid = head.Grid;
    p.Specular = 0.3; // and a light from the side beside the one at the viewer
    af::CompositeLight side;
    side.AtViewer = false;
    side.Direction = Vec3(1, 1, 0);
    p.Lights.push_back(side);
    const std::vector<float> expected = aftest::Render(scene.Samples, scene.Pyramid, p);
    // The march composites its lit samples in single precision as the plain kernel does, the
    // general compositing in double: within 1e-5 (2.1e-6 to 2.7e-6 on these views).
    const std::vector<float> marched = March(head, scene.Pyramid, pp, p, 3);
    EXPECT_LT(LargestDifference(marched, expected), 1e-5);
    // With the gradients in the bricks' layout (their taps read from the bricks): within 1e-5.
    const std::vector<float> bricked =
      March(head, scene.Pyramid, pp, p, 3, nullptr, true, &gradients);
    EXPECT_LT(LargestDifference(bricked, expected), 1e-5);
    EXPECT_GT(*std::max_element(expected.begin(), expected.end()), 0.3f);
  }
}

TEST(RayMarching, DepthSegmentsJoinedByOverAreTheWholeRaysImage)
{
  // What N ranks of a parallel run each march (a depth segment of every ray), joined in depth
  // order: the one-process image within 1e-5, opaque rays (which stop early) included.
  const Head head = MakeHead(13, Vec3(300.0, -500.0, 200.0));
  const auto [gradients, bricks] = Lit(head);
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  const af::Mat34 P = aftest::Camera(target, Vec3(1, 0.3, 0.2), Vec3(0, 0, 1), 400.0);
  const af::PyramidParams pp = Unfiltered(-1000.0f);
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(head.Grid, P, pp, pyramid), "");
  for (af::CompositeMode mode : { af::CompositeMode::ColourOpacity, af::CompositeMode::OpacityOnly,
                                  af::CompositeMode::Shaded, af::CompositeMode::Additive })
  {
    af::CompositeParams p = CtParams(mode);
    p.SourceGradient = gradients.data();
    p.SourceGrid = head.Grid;
    p.AdditiveOffset = 1000.0;
    p.AdditiveVolume = head.Grid;
    const af::CompositeTables tables = af::PrepareComposite(p);
    af::RayMarch march(head.Voxels.data(), head.Grid, bricks, pyramid, pp, p, tables);
    const int components = af::CompositeComponents(mode);
    const std::size_t pixels = static_cast<std::size_t>(pyramid.Width()) * pyramid.Height();
    std::vector<float> whole(pixels * components);
    march.Rows(0, pyramid.Height(), whole.data());
    const float peak = *std::max_element(whole.begin(), whole.end());
    const double scale = mode == af::CompositeMode::Additive ? peak : 1.0;
    ASSERT_GT(peak, mode == af::CompositeMode::Additive ? 1e3f : 0.3f);
    std::size_t opaque = 0;
    for (std::size_t i = components - 1; i < whole.size(); i += components)
    {
      opaque += whole[i] > 0.999f ? 1 : 0;
    }
    if (mode != af::CompositeMode::Additive)
    {
      EXPECT_GT(opaque, pixels / 20) << "rays that terminate early";
    }
    for (int parts : { 1, 2, 3, 5 })
    {
      std::vector<std::vector<float>> images(parts, std::vector<float>(whole.size()));
      std::vector<const float*> segments;
      // Even segments, and uneven ones as balancing makes them.
      af::SegmentBounds bounds = af::EvenSegments(parts);
      if (parts == 3)
      {
        bounds = { 0.0, 0.2, 0.35, 1.0 };
      }
      for (int part = 0; part < parts; ++part)
      {
        int first = 0, last = 0;
        af::SegmentSlices(pyramid.Slices, bounds, part, first, last);
        march.MarchSlices(first, last);
        march.Rows(0, pyramid.Height(), images[part].data());
        segments.push_back(images[part].data());
        if (parts == 2)
        {
          // Both halves of the rays hold part of the head.
          EXPECT_GT(*std::max_element(images[part].begin(), images[part].end()), 0.1f * peak)
            << af::CompositeModeName(mode) << ", part " << part;
        }
      }
      std::vector<float> joined(whole.size());
      af::CompositeSegments(segments, components, pixels, joined.data());
      const double difference = LargestDifference(joined, whole);
      if (parts == 1)
      {
        EXPECT_EQ(difference, 0.0) << af::CompositeModeName(mode);
      }
      // Measured: 1.2e-6 (ten float ulps of an opaque pixel), Additive 1.3e-7 of its peak.
      EXPECT_LT(difference, 3e-6 * scale)
        << af::CompositeModeName(mode) << ", " << parts << " parts";
    }
    march.MarchSlices(0, pyramid.Slices - 1);
  }
}

namespace
{
/// A march of the head (rows in 3 parts) that keeps its samples in `keep`, or reads them from
/// `kept` (`read` says whether it could); its image, and the samples it interpolated.
std::vector<float> MarchKeeping(const Head& head, const af::BrickMap& bricks,
                                const af::PyramidGeometry& pyramid, const af::PyramidParams& pp,
                                const af::CompositeParams& p, af::KeptSamples* keep,
                                const af::KeptSamples* kept, bool* read, std::size_t& samples)
{
  const af::CompositeTables tables = af::PrepareComposite(p);
  af::RayMarch march(head.Voxels.data(), head.Grid, bricks, pyramid, pp, p, tables);
  if (keep)
  {
    march.KeepSamples(*keep);
  }
  if (kept)
  {
    *read = march.ReadKeptSamples(*kept);
  }
  std::vector<float> image(static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() *
                           af::CompositeComponents(p.Mode));
  samples = 0;
  const int h = pyramid.Height();
  for (int s = 0; s < 3; ++s)
  {
    samples += march.Rows(s * h / 3, (s + 1) * h / 3, image.data());
  }
  return image;
}

/// p's opacities times `factor` (at most 1), and `air` for the air's.
af::CompositeParams Edited(af::CompositeParams p, float factor, float air = 0.0f)
{
  for (std::size_t e = 0; e < p.Table.Opacity.size(); ++e)
  {
    const double s =
      p.Table.Minimum + (p.Table.Maximum - p.Table.Minimum) * e / (p.Table.Opacity.size() - 1);
    p.Table.Opacity[e] = s < -200 ? air : std::min(1.0f, factor * p.Table.Opacity[e]);
  }
  return p;
}
} // namespace

TEST(RayMarching, SamplesKeptForATransferFunctionEditGiveTheImageOfAFreshMarch)
{
  // A march keeps its samples; marches of the same rays with other maps read them: more opaque
  // (rays end sooner), less opaque (rays live past where the kept march stopped them: those
  // slices are sampled again), recoloured, relit (Shaded keeps the light of the samples it lit,
  // for a march with the same lighting), and with the air made visible (bricks the kept march
  // passed over as empty: nothing is read). Each image is the fresh march's to the bit, Colour
  // Opacity and Shaded.
  const Head head = MakeHead(21);
  const auto [gradients, bricks] = Lit(head);
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  const af::Mat34 P = aftest::Camera(target, Vec3(1, 0.3, 0.2), Vec3(0, 0, 1), 400.0);
  const af::PyramidParams pp = Unfiltered(-1000.0f);
  const af::PyramidGeometry pyramid = aftest::Pyramid(head.Voxels, head.Grid, P, pp).Pyramid;
  for (af::CompositeMode mode : { af::CompositeMode::ColourOpacity, af::CompositeMode::Shaded })
  {
    af::CompositeParams p = CtParams(mode);
    p.SourceGradient = gradients.data();
    p.SourceGrid = head.Grid;
    af::KeptSamples keep;
    std::size_t first = 0, samples = 0, fresh = 0;
    bool read = false;
    const std::vector<float> kept =
      MarchKeeping(head, bricks, pyramid, pp, p, &keep, nullptr, nullptr, first);
    EXPECT_EQ(kept, MarchKeeping(head, bricks, pyramid, pp, p, nullptr, nullptr, nullptr, fresh));
    EXPECT_GT(keep.Stored.load(), first / 2); // every sampled slice of every tile

    af::CompositeParams recoloured = p;
    for (float& c : recoloured.Table.Colour)
    {
      c = 1.0f - c;
    }
    // Shaded keeps each lit sample's light too: another lighting must not read it.
    af::CompositeParams relit = Edited(p, 1.25f);
    relit.Ambient = 0.1;
    relit.Specular = 0.4;
    const struct
    {
      const char* Name;
      af::CompositeParams Params;
      bool Reads;
    } edits[] = { { "more opaque", Edited(p, 1.25f), true },
                  { "less opaque", Edited(p, 0.2f), true },
                  { "recoloured", recoloured, true },
                  { "relit and more opaque", relit, true },
                  { "air visible", Edited(p, 1.0f, 0.01f), false } };
    for (const auto& edit : edits)
    {
      const std::vector<float> image =
        MarchKeeping(head, bricks, pyramid, pp, edit.Params, nullptr, &keep, &read, samples);
      const std::vector<float> expected =
        MarchKeeping(head, bricks, pyramid, pp, edit.Params, nullptr, nullptr, nullptr, fresh);
      const std::string what = std::string(af::CompositeModeName(mode)) + ", " + edit.Name;
      EXPECT_EQ(read, edit.Reads) << what;
      EXPECT_EQ(LargestDifference(image, expected), 0.0) << what;
      EXPECT_GT(*std::max_element(expected.begin(), expected.end()), 0.2f) << what;
      if (edit.Reads && edit.Params.Table.Opacity[40] >= p.Table.Opacity[40])
      {
        EXPECT_EQ(samples, 0u) << what; // every sample it needed was kept
      }
      else if (edit.Reads)
      {
        EXPECT_GT(samples, 0u) << what;    // the rays that live on are sampled again
        EXPECT_LT(samples, fresh) << what; // and only those
      }
      else
      {
        EXPECT_EQ(samples, fresh) << what;
      }
    }
    // A head with a bright voxel in every brick (none is ever empty), kept with the soft tissue
    // transparent at the table's low end, read with the usual map: the soft tissue's samples,
    // which the kept march neither composited nor lit, are lit now.
    Head dotted = head;
    const auto& n = dotted.Grid.Dimensions;
    for (int k = 1; k < n[2]; k += 4)
      for (int j = 1; j < n[1]; j += 4)
        for (int i = 1; i < n[0]; i += 4)
          dotted.Voxels[(static_cast<std::size_t>(k) * n[1] + j) * n[0] + i] = 1000.0f;
    const auto [dottedGradients, dottedBricks] = Lit(dotted);
    af::CompositeParams low = p, hiddenLow = p;
    low.SourceGradient = hiddenLow.SourceGradient = dottedGradients.data();
    for (std::size_t e = 0; e < p.Table.Opacity.size(); ++e)
    {
      const double value = -1000 + 2200.0 * e / (p.Table.Opacity.size() - 1);
      hiddenLow.Table.Opacity[e] = value < 100 ? 0.0f : p.Table.Opacity[e];
    }
    af::KeptSamples lowEnd;
    MarchKeeping(dotted, dottedBricks, pyramid, pp, hiddenLow, &lowEnd, nullptr, nullptr, first);
    const std::vector<float> shown =
      MarchKeeping(dotted, dottedBricks, pyramid, pp, low, nullptr, &lowEnd, &read, samples);
    const std::vector<float> expected =
      MarchKeeping(dotted, dottedBricks, pyramid, pp, low, nullptr, nullptr, nullptr, fresh);
    EXPECT_TRUE(read) << af::CompositeModeName(mode);
    EXPECT_EQ(LargestDifference(shown, expected), 0.0)
      << af::CompositeModeName(mode) << ", the low end shown";

    // Another pyramid of another size is not read.
    af::PyramidGeometry other = pyramid;
    other.I1 -= 3;
    af::KeptSamples none;
    const af::CompositeTables tables = af::PrepareComposite(p);
    af::RayMarch march(head.Voxels.data(), head.Grid, bricks, other, pp, p, tables);
    EXPECT_FALSE(march.ReadKeptSamples(keep));
    EXPECT_FALSE(march.ReadKeptSamples(none));
  }
}

TEST(RayMarching, RefusesWhatOnlyTheMaterialisedPyramidComputes)
{
  const Head head = MakeHead(8);
  const af::Mat34 P = aftest::Camera(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0), 750.0);
  af::PyramidParams pp = Unfiltered(-1000.0f);
  af::PyramidGeometry pyramid;
  ASSERT_EQ(af::PlanPyramid(head.Grid, P, pp, pyramid), "");
  af::CompositeParams p = CtParams(af::CompositeMode::Shaded);
  EXPECT_NE(af::CheckMarch(pyramid, pp, p), ""); // Shaded without the volume's gradients
  p = CtParams(af::CompositeMode::Gradient);
  EXPECT_NE(af::CheckMarch(pyramid, pp, p), "");
  p = CtParams(af::CompositeMode::ColourOpacity);
  p.Preintegrated = true;
  EXPECT_NE(af::CheckMarch(pyramid, pp, p), "");
  p.Preintegrated = false;
  EXPECT_EQ(af::CheckMarch(pyramid, pp, p), "");
  pp.Interpolation = af::Kernel::CubicBSpline;
  EXPECT_NE(af::CheckMarch(pyramid, pp, p), "");
  pp.Interpolation = af::Kernel::Linear;
  pp.Feather = 3.0;
  ASSERT_EQ(af::PlanPyramid(head.Grid, P, pp, pyramid), "");
  EXPECT_NE(af::CheckMarch(pyramid, pp, p), "");
}

TEST(BrickMap, HoldsTheRangeAndTheValuesOfEveryTapItsSamplesRead)
{
  const Head head = MakeHead(9);
  const af::BrickMap map = af::BuildBrickMap(head.Voxels.data(), head.Grid);
  const auto& n = head.Grid.Dimensions;
  ASSERT_EQ(map.Bricks[0], (n[0] - 2) / 8 + 1);
  std::mt19937 rng(1);
  for (int trial = 0; trial < 2000; ++trial)
  {
    // A random interior floor and its eight taps lie within its brick's range.
    const int f[3] = { int(rng() % (n[0] - 1)), int(rng() % (n[1] - 1)), int(rng() % (n[2] - 1)) };
    const std::size_t b =
      (static_cast<std::size_t>(f[2] / 8) * map.Bricks[1] + f[1] / 8) * map.Bricks[0] + f[0] / 8;
    for (int c = 0; c < 8; ++c)
    {
      const int x = f[0] + (c & 1), y = f[1] + (c >> 1 & 1), z = f[2] + (c >> 2 & 1);
      const float v = head.Voxels[(static_cast<std::size_t>(z) * n[1] + y) * n[0] + x];
      EXPECT_LE(map.Minimum[b], v);
      EXPECT_GE(map.Maximum[b], v);
      // The bricked copy holds the same tap one, Stored or Stored^2 further along x, y, z.
      constexpr int S = af::BrickMap::Stored;
      EXPECT_EQ(map.Voxels[map.At(f) + (c & 1) + S * (c >> 1 & 1) + S * S * (c >> 2 & 1)], v);
    }
  }
}

TEST(BrickMap, GradientsFromTheBricksAreTheFieldsTrilinearGradients)
{
  // At random interior points, up to the last cell of every axis: the bricked gradient is the
  // trilinear interpolation of the stored gradients, computed here from the volume's own layout.
  const Head head = MakeHead(13);
  const auto [gradients, map] = Lit(head);
  const auto& n = head.Grid.Dimensions;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 4000; ++trial)
  {
    double x[3];
    int f[3];
    for (int a = 0; a < 3; ++a)
    {
      // Every tenth point in the last cell along this axis.
      x[a] = trial % 10 == a ? n[a] - 2 + 0.999 * unit(rng) : (n[a] - 1) * unit(rng) * 0.9999;
      f[a] = static_cast<int>(x[a]);
    }
    double scalar[3];
    af::InterpolateBrickedGradient(map, f, x, scalar);
    for (int c = 0; c < 3; ++c)
    {
      double expected = 0.0, largest = 0.0;
      for (int corner = 0; corner < 8; ++corner)
      {
        double weight = 1.0;
        int v[3];
        for (int a = 0; a < 3; ++a)
        {
          const int up = corner >> a & 1;
          v[a] = f[a] + up;
          weight *= up ? x[a] - f[a] : 1.0 - (x[a] - f[a]);
        }
        const float tap =
          gradients[3 * ((static_cast<std::size_t>(v[2]) * n[1] + v[1]) * n[0] + v[0]) + c];
        expected += weight * tap;
        largest = std::max(largest, std::abs(static_cast<double>(tap)));
      }
      // The kernel differences neighbouring taps in single precision.
      EXPECT_NEAR(scalar[c], expected, 1e-6 * (1.0 + largest));
    }
  }
}

TEST(ShadedLanes, EightSamplesGetTheirDoublePrecisionLightAndBothKernelsAgree)
{
  // Random samples of the head on a turned grid, lit by a light at the viewer and one from the
  // side with a specular term: the single-precision light is the double-precision one (the
  // stronger of the two gradients, then Lighting) within a few parts in 10^6, except where the
  // lanes say the choice was too close to call; the AVX2 kernel gives the scalar one's bits.
  const Head head = MakeHead(14, Vec3(800.0, -300.0, 1200.0));
  const auto [gradients, map] = Lit(head);
  af::CompositeParams p = CtParams(af::CompositeMode::Shaded);
  p.Specular = 0.3;
  af::CompositeLight side;
  side.AtViewer = false;
  side.Direction = Vec3(1, -2, 0.5);
  side.Intensity = 0.6;
  p.Lights.push_back(side);
  const af::Mat3 fromIndex =
    (head.Grid.Spacing.cwiseInverse().asDiagonal() * head.Grid.Direction.inverse()).transpose();
  af::ShadedLighting lighting;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      lighting.Matrix[3 * r + c] = static_cast<float>(fromIndex(r, c));
  lighting.Ambient = static_cast<float>(p.Ambient);
  lighting.Diffuse = static_cast<float>(p.Diffuse);
  lighting.Specular = static_cast<float>(p.Specular);
  lighting.SpecularPower = p.SpecularPower;
  for (const af::CompositeLight& l : p.Lights)
    lighting.Intensity.push_back(static_cast<float>(l.Intensity));

  constexpr int W = af::ShadedLanes::Width;
  const auto& n = head.Grid.Dimensions;
  for (int a = 0; a < 3; ++a)
    lighting.Limit[a] = n[a] - 1;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> lit(6 * p.Lights.size() * W);
  std::vector<double> front(3 * W);
  int compared = 0, ties = 0, outside = 0;
  for (int group = 0; group < 400; ++group)
  {
    af::ShadedLanes lanes, scalar;
    // Eight samples along a slice row, somewhere in the volume (now and then partly beyond it).
    lanes.Pixel = static_cast<int>(100 * unit(rng));
    for (int a = 0; a < 3; ++a)
    {
      lanes.Step[a] = 0.8 * (unit(rng) - 0.5);
      lanes.Row[a] = 2.0 + (n[a] - 4.0) * unit(rng) - lanes.Pixel * lanes.Step[a] +
        (group % 7 == 0 ? 0.4 * n[a] : 0.0);
    }
    std::vector<af::RayLighting> rays(W);
    for (int q = 0; q < W; ++q)
    {
      const Vec3 direction(unit(rng) - 0.5, unit(rng) - 0.5, 1.0 + unit(rng));
      af::PrepareLighting(p, direction, rays[q]);
      for (std::size_t l = 0; l < p.Lights.size(); ++l)
        for (int c = 0; c < 3; ++c)
        {
          lit[(6 * l + c) * W + q] = static_cast<float>(rays[q].Towards[l](c));
          lit[(6 * l + 3 + c) * W + q] = static_cast<float>(rays[q].Half[l](c));
        }
      // Every fifth group's front end is the sample itself: equal strengths, a tie.
      for (int a = 0; a < 3; ++a)
        front[a * W + q] = group % 5 == 0 ? 0.0 : 0.6 * (unit(rng) - 0.5);
      lanes.Shade[q] = q != 5 || group % 2 == 0; // some lanes are not lit
    }
    lanes.Front = front.data();
    lanes.Lit = lit.data();
    lanes.Stride = W;
    scalar = lanes;
    af::ShadeLanes(map, lighting, lanes, af::ShadedLanesVector(map));
    af::ShadeLanes(map, lighting, scalar, false);
    EXPECT_EQ(lanes.Double, scalar.Double);
    for (int q = 0; q < W; ++q)
    {
      // The lanes the caller lights in double.
      const bool twice = lanes.Shade[q] && (!lanes.Fast[q] || lanes.Tie[q]);
      EXPECT_EQ((lanes.Double >> q & 1u) != 0, twice) << "lane " << q;
    }
    for (int q = 0; q < W; ++q)
    {
      if (!lanes.Shade[q])
        continue;
      // The points the caller composites, and whether they read the bricks.
      bool inside = true;
      for (int s = 0; s < 2; ++s)
        for (int a = 0; a < 3; ++a)
        {
          const double x = lanes.Row[a] + (lanes.Pixel + q) * lanes.Step[a] +
            (s == 1 ? front[a * W + q] : 0.0);
          EXPECT_EQ(lanes.Point[q][s][a], x);
          EXPECT_EQ(scalar.Point[q][s][a], x);
          inside = inside && x >= 0.0 && x < n[a] - 1;
        }
      EXPECT_EQ(lanes.Fast[q], inside);
      EXPECT_EQ(scalar.Fast[q], inside);
      outside += inside ? 0 : 1;
    }
    for (int q = 0; q < W; ++q)
    {
      if (!lanes.Fast[q])
        continue;
      EXPECT_EQ(lanes.Light[q], scalar.Light[q]);
      EXPECT_EQ(lanes.Tie[q], scalar.Tie[q]);
      // The front end at the sample: a tie, unless both gradients are zero (the air around the
      // head is uniform here), which is no tie.
      const double* x = lanes.Point[q][0];
      const int f0[3] = { int(x[0]), int(x[1]), int(x[2]) };
      double at[3];
      af::InterpolateBrickedGradient(map, f0, x, at);
      const bool zero = at[0] == 0.0 && at[1] == 0.0 && at[2] == 0.0;
      if (group % 5 == 0)
        EXPECT_EQ(lanes.Tie[q], !zero);
      if (lanes.Tie[q])
      {
        ++ties;
        continue;
      }
      Vec3 g[2];
      for (int s = 0; s < 2; ++s)
      {
        const double* point = lanes.Point[q][s];
        const int f[3] = { int(point[0]), int(point[1]), int(point[2]) };
        double index[3];
        af::InterpolateBrickedGradient(map, f, point, index);
        g[s] = fromIndex * Vec3(index[0], index[1], index[2]);
      }
      const Vec3 stronger = g[1].squaredNorm() > g[0].squaredNorm() ? g[1] : g[0];
      const double expected = af::Lighting(p, stronger, rays[q]);
      EXPECT_NEAR(lanes.Light[q], expected, 5e-6 * expected);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(ties, 200);
  EXPECT_GT(outside, 20);
}

TEST(BrickMap, TheWarpReadsTheSameSamplesFromTheBricks)
{
  // Any camera, supersampled or not: the pyramid warped with the bricks' vector kernel is the
  // pyramid warped from the volume itself, sample for sample.
  const Head head = MakeHead(12, Vec3(-2.0e3, 1.0e3, 40.0));
  const af::BrickMap bricks = af::BuildBrickMap(head.Voxels.data(), head.Grid);
  if (!af::BrickedVectorKernel(bricks))
  {
    GTEST_SKIP() << "this processor has no AVX2: the warp reads the volume itself";
  }
  const Vec3 target = aftest::PointOf(head.Grid, Vec3(28, 31, 20));
  for (const Case& c : Cases)
  {
    for (af::Antialias aa : { af::Antialias::Off, af::Antialias::Supersampled })
    {
      af::PyramidParams pp = Unfiltered(-1000.0f);
      pp.Antialiasing = aa;
      pp.PixelStep = aa == af::Antialias::Supersampled ? 10 : 1; // coarse enough to supersample
      af::PyramidGeometry pyramid;
      ASSERT_EQ(af::PlanPyramid(head.Grid, aftest::Camera(target, c.Towards, c.Down, c.Distance),
                                pp, pyramid),
                "");
      ASSERT_EQ(pyramid.Supersampling, aa == af::Antialias::Supersampled ? 2 : 1);
      const std::size_t count =
        static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() * pyramid.Slices;
      std::vector<float> plain(count), bricked(count);
      af::ResamplePyramidSlices(head.Voxels.data(), head.Grid, pyramid, pp, 0, pyramid.Slices,
                                plain.data());
      af::ResamplePyramidSlices(head.Voxels.data(), head.Grid, pyramid, pp, 0, pyramid.Slices,
                                bricked.data(), &bricks);
      EXPECT_EQ(LargestDifference(plain, bricked), 0.0)
        << "supersampling " << pyramid.Supersampling;
    }
  }
}
