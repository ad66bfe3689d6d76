/**
 * @file afMatte.h
 * @brief Mattes of the over compositing: a plane, a sphere or a box in frame mm that keeps its
 * inside or its outside, feathered by a Gaussian edge, and the depth ramp of depth cueing; made
 * from plain descriptions of ParaView's implicit functions (vtkPlane, vtkSphere, vtkBox).
 *
 * A matte multiplies a sample's extinction by its factor at the sample's frame point X: with d the
 * signed distance of X to the shape (negative inside) and sigma = Feather / (2 sqrt(2 ln 2)), the
 * inside factor is Phi(-d / sigma) (Phi the standard normal CDF: one half on the surface, the
 * edge's derivative a Gaussian of FWHM Feather), or the step d <= 0 when Feather is 0; "out" is one
 * minus it.
 */
#pragma once

#include "afRigidTransform.h"

#include <string>

namespace af
{
struct Matte
{
  enum Shape
  {
    Plane = 0,    ///< inside: Normal . (X - Centre) <= 0
    Sphere = 1,   ///< inside: |X - Centre| <= Radius
    Box = 2,      ///< inside: |Axes (X - Centre)|_i <= HalfSize_i (Axes' rows the box's unit axes)
    DepthRamp = 3 ///< colour times 1 - Strength (z - near) / (far - near)
  };
  Shape Kind = Plane;
  bool Inside = true; ///< "in" keeps the inside, "out" the outside
  Vec3 Centre = Vec3::Zero();
  Vec3 Normal = Vec3::UnitZ();
  Vec3 HalfSize = Vec3::Ones();
  Mat3 Axes = Mat3::Identity(); ///< box only: rows are its axes in frame coordinates (orthonormal)
  double Radius = 1.0;
  double Feather = 0.0;  ///< FWHM of the Gaussian edge, mm (0: sharp)
  double Strength = 0.5; ///< depth ramp only
};

/// The opacity factor of a plane, sphere or box matte at frame point X (mm), 0..1; 1 for a depth
/// ramp (which weighs the colour by depth, not the extinction by position).
double MatteFactor(const Matte& matte, const Vec3& X);

/// An implicit function's parameters as ParaView holds them, before they are checked: its kind,
/// its shape in its own coordinates, and its transform (vtkImplicitFunction::SetTransform), which
/// takes a frame point X to the shape's coordinates y = ShapeFromFrame X.
struct MatteShape
{
  enum Kind
  {
    Plane = 0,  ///< vtkPlane: Origin, Normal
    Sphere = 1, ///< vtkSphere: Centre, Radius
    Box = 2,    ///< vtkBox: Minimum, Maximum (XMin, XMax)
    Other = 3   ///< another implicit function (refused; TypeName says which)
  };
  enum Transformation
  {
    None = 0,     ///< no transform: frame coordinates
    Linear = 1,   ///< ShapeFromFrame
    NonLinear = 2 ///< refused
  };
  Kind Type = Plane;
  std::string TypeName; ///< the implicit function's class, for messages
  Vec3 Origin = Vec3::Zero(), Normal = Vec3::UnitZ();
  Vec3 Centre = Vec3::Zero();
  double Radius = 0.5;
  Vec3 Minimum = Vec3::Zero(), Maximum = Vec3::Ones();
  Transformation Transform = None;
  Mat4 ShapeFromFrame = Mat4::Identity();
};

/// The matte of `shape` keeping its inside (`inside`) or its outside, with an edge of `feather` mm
/// FWHM; "" or what to fix. A box's frame shape is a box when the columns of the inverse of
/// ShapeFromFrame's linear part are orthogonal (a rotation and a scaling, as ParaView's Box widget
/// makes it: position, rotation, length); they give its axes and half sizes. A plane or sphere must
/// not be transformed (a transform other than the identity is refused), nor any shape non-linearly.
std::string MatteFromShape(const MatteShape& shape, bool inside, double feather, Matte& matte);
} // namespace af
