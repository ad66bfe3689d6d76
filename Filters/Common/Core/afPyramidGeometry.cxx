#include "afPyramidGeometry.h"

#include <cmath>

namespace af
{
double PyramidGeometry::Depth(int k) const
{
  return this->Slices > 1 ? this->FarDepth - k * this->DepthStep() : this->FarDepth;
}

double PyramidGeometry::BlurSigma() const
{
  return std::sqrt(this->AntialiasingSigma * this->AntialiasingSigma +
                   this->FeatherSigma * this->FeatherSigma);
}

double PyramidGeometry::DepthStep() const
{
  return this->Slices > 1 ? (this->FarDepth - this->NearDepth) / (this->Slices - 1) : 0.0;
}

Vec3 PyramidGeometry::Point(double i, double j, int k) const
{
  const Mat3 M = this->P.leftCols<3>();
  return M.inverse() * (this->Depth(k) * Vec3(i, j, 1.0) - this->P.col(3));
}
} // namespace af
