// The lighting of the Shaded mode, shared by the pyramid's compositing and the fused path.
#include "afOverCompositing.h"

#include <cmath>

namespace af
{
double Lighting(const CompositeParams& p, const Vec3& g, const Vec3& direction)
{
  double light = p.Ambient;
  const double magnitude = g.norm();
  if (!(magnitude > 0))
  {
    return light + p.Diffuse; // no surface: lit as if facing the light
  }
  const Vec3 normal = g / magnitude;
  const Vec3 view = -direction.normalized();
  for (const CompositeLight& l : p.Lights)
  {
    const Vec3 L = l.AtViewer ? view : Vec3(l.Direction.normalized());
    const double diffuse = std::abs(normal.dot(L));
    const Vec3 half = (L + view).normalized();
    const double specular =
      p.Specular > 0 ? std::pow(std::abs(normal.dot(half)), p.SpecularPower) : 0.0;
    light += l.Intensity * (p.Diffuse * diffuse + p.Specular * specular);
  }
  return light;
}
} // namespace af
