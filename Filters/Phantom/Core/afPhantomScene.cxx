#include "afPhantomScene.h"

#include <cmath>

namespace af
{
namespace
{
// One node of a vessel tree: its centre (frame mm), radius (mm) and parent (-1 for the root).
struct VesselNode
{
  double X, Y, Z;
  double Radius;
  int Parent;
};

// The left hemisphere's tree: an internal carotid trunk that divides into middle, anterior and
// posterior branches. The right tree is its mirror image, shifted and pruned so the two differ.
constexpr VesselNode LeftTree[] = {
  { 14, -6, -62, 2.4, -1 }, // 0 internal carotid, entering from below
  { 16, -9, -32, 2.3, 0 },  // 1
  { 19, -12, -6, 2.2, 1 },  // 2 division
  { 34, -10, 0, 1.7, 2 },   // 3 middle cerebral
  { 48, -7, 8, 1.4, 3 },    // 4
  { 52, 6, 16, 1.0, 4 },    // 5
  { 50, -22, 22, 1.0, 4 },  // 6
  { 42, 18, 30, 0.8, 5 },   // 7
  { 7, -30, 6, 1.5, 2 },    // 8 anterior cerebral
  { 5, -52, 24, 1.2, 8 },   // 9
  { 4, -42, 46, 1.0, 9 },   // 10
  { 4, -14, 56, 0.8, 10 },  // 11
  { 14, 22, -2, 1.3, 2 },   // 12 posterior branch
  { 22, 46, 8, 1.0, 12 },   // 13
  { 28, 60, 14, 0.8, 13 },  // 14
};

void AddTree(const VesselNode* nodes, int count, double mirrorX, const Vec3& shift, int skipNode,
             std::vector<Frustum>& segments, std::vector<Sphere>& joints)
{
  std::vector<int> children(count, 0);
  for (int i = 0; i < count; ++i)
  {
    if (nodes[i].Parent >= 0 && i != skipNode)
    {
      ++children[nodes[i].Parent];
    }
  }
  const auto position = [&](int i) -> Vec3
  { return Vec3(mirrorX * nodes[i].X, nodes[i].Y, nodes[i].Z) + shift; };
  for (int i = 0; i < count; ++i)
  {
    if (i == skipNode || nodes[i].Parent < 0)
    {
      continue;
    }
    const int p = nodes[i].Parent;
    Frustum f;
    f.Start = position(p);
    f.End = position(i);
    f.StartRadius = nodes[p].Radius;
    f.EndRadius = nodes[i].Radius;
    segments.push_back(f);
    // A sphere at every inner node closes the gap between segments meeting at an angle.
    if (children[i] > 0)
    {
      joints.push_back(Sphere{ position(i), nodes[i].Radius });
    }
  }
}

Ellipsoid MakeEllipsoid(const Vec3& centre, const Vec3& semiAxes, const Mat3& axes)
{
  Ellipsoid e;
  e.Centre = centre;
  e.SemiAxes = semiAxes;
  e.Axes = axes;
  return e;
}

// Quick rejection of a ray that misses a ball around a primitive (unit direction).
inline bool RayMissesBall(const Vec3& origin, const Vec3& direction, const Vec3& centre,
                          double radius)
{
  const Vec3 w = centre - origin;
  return w.cross(direction).squaredNorm() > radius * radius;
}
} // namespace

const char* TissueName(Tissue t)
{
  static const char* const names[TissueCount] = { "Air",    "Scalp",  "Skull", "Brain", "Ventricle",
                                                  "Lesion", "Vessel", "Rod",   "Pellet" };
  return t < TissueCount ? names[t] : "Unknown";
}

double TissueValue(Tissue t, Modality modality)
{
  // CT in Hounsfield units (contrast-enhanced vessels, aluminium rods); MR as a T1-weighted
  // contrast-enhanced series (dark bone and CSF, bright fat, vessels and copper-sulphate rods).
  static const double ct[TissueCount] = { -1000, 40, 1200, 35, 8, 65, 260, 2200, 3000 };
  static const double mr[TissueCount] = { 0, 620, 60, 420, 120, 700, 860, 950, 0 };
  const double* table = modality == Modality::CT ? ct : mr;
  return t < TissueCount ? table[t] : 0.0;
}

double TissueAttenuation(Tissue t)
{
  // Linear attenuation (1/mm) near 60 keV; vessels hold blood plus ContrastAttenuation().
  static const double mu[TissueCount] = { 0.0,    0.0200, 0.0450, 0.0196, 0.0190,
                                          0.0198, 0.0805, 0.0,    0.80 };
  return t < TissueCount ? mu[t] : 0.0;
}

double ContrastAttenuation()
{
  return 0.06;
}

PhantomScene::PhantomScene(const FrameModel& frame, Modality modality)
  : Frame(frame)
{
  // Head: scalp, skull and brain share a centre and a slight forward pitch of the head in the
  // frame.
  const Mat3 headAxes = RotationAboutAxis(Vec3::UnitX(), -5.0);
  const Vec3 headCentre(0.0, 4.0, 6.0);
  this->Regions.push_back({ MakeEllipsoid(headCentre, Vec3(74, 94, 84), headAxes), Scalp, Air });
  this->Regions.push_back({ MakeEllipsoid(headCentre, Vec3(70, 90, 80), headAxes), Skull, Scalp });
  this->Regions.push_back({ MakeEllipsoid(headCentre, Vec3(64, 84, 74), headAxes), Brain, Skull });
  this->Regions.push_back(
    { MakeEllipsoid(Vec3(12, 2, 12), Vec3(6, 22, 10), RotationAboutAxis(Vec3::UnitZ(), -8.0)),
      Ventricle, Brain });
  this->Regions.push_back(
    { MakeEllipsoid(Vec3(-12, 2, 12), Vec3(6, 22, 10), RotationAboutAxis(Vec3::UnitZ(), 8.0)),
      Ventricle, Brain });
  this->Regions.push_back(
    { MakeEllipsoid(Vec3(32, -30, 28), Vec3(8, 8, 8), Mat3::Identity()), Lesion, Brain });

  const int nodeCount = static_cast<int>(sizeof(LeftTree) / sizeof(LeftTree[0]));
  AddTree(LeftTree, nodeCount, 1.0, Vec3::Zero(), -1, this->VesselSegments, this->VesselJoints);
  AddTree(LeftTree, nodeCount, -1.0, Vec3(0.0, 3.0, -2.0), 7, this->VesselSegments,
          this->VesselJoints);

  const std::string modalityName = modality == Modality::CT ? "CT" : "MR";
  for (const FrameLocalizer& loc : frame.Localizers)
  {
    if (!loc.UsedBy(modalityName))
    {
      continue;
    }
    for (const FrameRod& rod : loc.Rods)
    {
      Frustum f;
      f.Start = rod.Start;
      f.End = rod.End;
      f.StartRadius = f.EndRadius = 0.5 * loc.RodDiameter;
      this->Rods.push_back({ f, rod.Name });
    }
  }
  for (const FramePellet& pellet : frame.Pellets)
  {
    this->Pellets.push_back(Sphere{ pellet.Position, 0.5 * pellet.Diameter });
  }
}

bool PhantomScene::InVessel(const Vec3& p) const
{
  for (const Frustum& f : this->VesselSegments)
  {
    if (f.Contains(p))
    {
      return true;
    }
  }
  for (const Sphere& s : this->VesselJoints)
  {
    if (s.Contains(p))
    {
      return true;
    }
  }
  return false;
}

Tissue PhantomScene::Classify(const Vec3& p, bool includeRods) const
{
  for (const RodShape& rod : this->Rods)
  {
    if (includeRods && rod.Shape.Contains(p))
    {
      return Rod;
    }
  }
  if (this->InVessel(p))
  {
    return Vessel;
  }
  for (auto it = this->Regions.rbegin(); it != this->Regions.rend(); ++it)
  {
    if (it->Shape.Contains(p))
    {
      return it->Inside;
    }
  }
  return Air;
}

bool PhantomScene::NearSurface(const Vec3& p, double radius) const
{
  for (const Region& region : this->Regions)
  {
    if (region.Shape.SurfaceDistanceLowerBound(p) < radius)
    {
      return true;
    }
  }
  for (const Frustum& f : this->VesselSegments)
  {
    if (f.AxisDistance(p) < f.MaxRadius() + radius)
    {
      return true;
    }
  }
  for (const RodShape& rod : this->Rods)
  {
    if (rod.Shape.AxisDistance(p) < rod.Shape.MaxRadius() + radius)
    {
      return true;
    }
  }
  return false;
}

LineIntegrals PhantomScene::Integrate(const Vec3& origin, const Vec3& direction, double tMin,
                                      double tMax) const
{
  LineIntegrals result;
  Interval hit;
  for (const Region& region : this->Regions)
  {
    if (region.Shape.Intersect(origin, direction, hit))
    {
      result.Anatomy += (TissueAttenuation(region.Inside) - TissueAttenuation(region.Outside)) *
        ClippedLength(hit, tMin, tMax);
    }
  }

  thread_local std::vector<Interval> vesselHits;
  vesselHits.clear();
  for (const Frustum& f : this->VesselSegments)
  {
    const double halfLength = 0.5 * (f.End - f.Start).norm();
    if (!RayMissesBall(origin, direction, 0.5 * (f.Start + f.End), halfLength + f.MaxRadius()) &&
        f.Intersect(origin, direction, hit))
    {
      vesselHits.push_back(hit);
    }
  }
  for (const Sphere& s : this->VesselJoints)
  {
    if (s.Intersect(origin, direction, hit))
    {
      vesselHits.push_back(hit);
    }
  }
  if (!vesselHits.empty())
  {
    // The vessels sit inside the brain: their tissue replaces brain along the union of the hits.
    const double length = UnionLength(vesselHits, tMin, tMax);
    result.Anatomy += (TissueAttenuation(Vessel) - TissueAttenuation(Brain)) * length;
    result.Contrast = ContrastAttenuation() * length;
  }

  for (const Sphere& s : this->Pellets)
  {
    if (!RayMissesBall(origin, direction, s.Centre, s.Radius) &&
        s.Intersect(origin, direction, hit))
    {
      result.Markers += TissueAttenuation(Pellet) * ClippedLength(hit, tMin, tMax);
    }
  }
  return result;
}
} // namespace af
