/**
 * @file afPhantomScene.h
 * @brief The analytic stereotactic phantom in frame millimetres: head, vessels, frame rods,
 * pellets.
 *
 * The head is a set of nested ellipsoids (scalp, skull, brain, two ventricles, a lesion); the
 * vessel tree is a union of truncated cones joined by spheres; the frame's N-localizer rods and DSA
 * pellets come from a frame model. A point is classified by priority (rod > vessel > lesion >
 * ventricle > brain > skull > scalp > air); a ray gets exact line integrals: nested regions by
 * differences of attenuation, the vessel tree by the length of the union of its intervals.
 */
#pragma once

#include "afAnalyticShapes.h"
#include "afFrameModel.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace af
{
enum class Modality
{
  CT = 0,
  MR = 1
};

/// Tissue labels of the phantom (the values of the "TissueLabel" array).
enum Tissue : std::uint8_t
{
  Air = 0,
  Scalp = 1,
  Skull = 2,
  Brain = 3,
  Ventricle = 4,
  Lesion = 5,
  Vessel = 6,
  Rod = 7,
  Pellet = 8,
  TissueCount = 9
};

const char* TissueName(Tissue t);

/// Image value of a tissue: Hounsfield units for CT, T1-weighted intensity (a.u.) for MR.
double TissueValue(Tissue t, Modality modality);

/// Linear X-ray attenuation of a tissue in 1/mm at the angiogram's effective energy.
double TissueAttenuation(Tissue t);

/// Extra attenuation of iodinated contrast in the vessels (1/mm): what subtraction leaves.
double ContrastAttenuation();

struct LineIntegrals
{
  double Anatomy = 0.0;  ///< head tissues and the contrast-filled vessels
  double Contrast = 0.0; ///< the contrast agent alone (the subtracted angiogram)
  double Markers = 0.0;  ///< the steel pellets alone
};

class PhantomScene
{
public:
  /// Build the scene with the localizers the modality uses (CT: three plates; MR: five).
  PhantomScene(const FrameModel& frame, Modality modality);

  /// The tissue at a point; rods can be left out (angiograms are taken without the CT/MR plates).
  Tissue Classify(const Vec3& framePoint, bool includeRods = true) const;

  /// True when a primitive's surface may lie within radius of p (a conservative test: false means
  /// the ball of that radius around p holds one tissue only).
  bool NearSurface(const Vec3& framePoint, double radius) const;

  /// Line integrals of attenuation along origin + t direction (unit), t in [tMin, tMax] (mm).
  LineIntegrals Integrate(const Vec3& origin, const Vec3& direction, double tMin,
                          double tMax) const;

  struct Region
  {
    Ellipsoid Shape;
    Tissue Inside;
    Tissue Outside; ///< the tissue of the region it is nested in
  };
  struct RodShape
  {
    Frustum Shape;
    std::string Name;
  };

  const std::vector<Region>& GetRegions() const { return this->Regions; }
  const std::vector<Frustum>& GetVesselSegments() const { return this->VesselSegments; }
  const std::vector<Sphere>& GetVesselJoints() const { return this->VesselJoints; }
  const std::vector<RodShape>& GetRods() const { return this->Rods; }
  const std::vector<Sphere>& GetPellets() const { return this->Pellets; }
  const FrameModel& GetFrameModel() const { return this->Frame; }

private:
  bool InVessel(const Vec3& p) const;

  FrameModel Frame;
  std::vector<Region> Regions; ///< outermost first
  std::vector<Frustum> VesselSegments;
  std::vector<Sphere> VesselJoints;
  std::vector<RodShape> Rods;
  std::vector<Sphere> Pellets;
};
} // namespace af
