// The lighting of the Shaded mode, shared by the pyramid's compositing and the fused path.
#include "afOverCompositing.h"

#include <cmath>

namespace af
{
void PrepareLighting(const CompositeParams& p, const Vec3& direction, RayLighting& out)
{
  out.View = -direction.normalized();
  out.Towards.resize(p.Lights.size());
  out.Half.resize(p.Lights.size());
  for (std::size_t i = 0; i < p.Lights.size(); ++i)
  {
    const CompositeLight& l = p.Lights[i];
    out.Towards[i] = l.AtViewer ? out.View : Vec3(l.Direction.normalized());
    out.Half[i] = (out.Towards[i] + out.View).normalized();
  }
}

double Lighting(const CompositeParams& p, const Vec3& g, const RayLighting& ray)
{
  double light = p.Ambient;
  const double magnitude = g.norm();
  if (!(magnitude > 0))
  {
    return light + p.Diffuse; // no surface: lit as if facing the light
  }
  const Vec3 normal = g / magnitude;
  for (std::size_t i = 0; i < p.Lights.size(); ++i)
  {
    const double diffuse = std::abs(normal.dot(ray.Towards[i]));
    const double specular =
      p.Specular > 0 ? std::pow(std::abs(normal.dot(ray.Half[i])), p.SpecularPower) : 0.0;
    light += p.Lights[i].Intensity * (p.Diffuse * diffuse + p.Specular * specular);
  }
  return light;
}

double Lighting(const CompositeParams& p, const Vec3& g, const Vec3& direction)
{
  RayLighting ray;
  PrepareLighting(p, direction, ray);
  return Lighting(p, g, ray);
}
} // namespace af
