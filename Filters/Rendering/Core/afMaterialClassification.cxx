#include "afMaterialClassification.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace af
{
bool MaterialTable(std::vector<Material> materials, double minimum, double maximum, int entries,
                   TransferTable& table, std::string& error)
{
  std::sort(materials.begin(), materials.end(),
            [](const Material& a, const Material& b) { return a.Value < b.Value; });
  if (materials.size() < 2 || entries < 2 || !(maximum > minimum) || !std::isfinite(minimum) ||
      !std::isfinite(maximum))
  {
    error = "a material classification needs two or more materials and a scalar range";
    return false;
  }
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    const Material& mat = materials[m];
    if (!std::isfinite(mat.Value) || !(mat.Opacity >= 0.0f && mat.Opacity <= 1.0f) ||
        (m > 0 && !(mat.Value > materials[m - 1].Value)))
    {
      error = "materials need finite, distinct values and opacities between 0 and 1";
      return false;
    }
  }
  table = TransferTable();
  table.Minimum = minimum;
  table.Maximum = maximum;
  table.Colour.resize(3 * static_cast<std::size_t>(entries));
  table.Opacity.resize(entries);
  for (int e = 0; e < entries; ++e)
  {
    const double value = minimum + (maximum - minimum) * e / (entries - 1);
    // The two materials around the value and the fraction of the upper one.
    std::size_t upper = 1;
    while (upper + 1 < materials.size() && value > materials[upper].Value)
    {
      ++upper;
    }
    const Material& a = materials[upper - 1];
    const Material& b = materials[upper];
    const double f = std::clamp((value - a.Value) / (b.Value - a.Value), 0.0, 1.0);
    const double wa = (1.0 - f) * a.Opacity, wb = f * b.Opacity;
    table.Opacity[e] = static_cast<float>(wa + wb);
    for (int k = 0; k < 3; ++k)
    {
      table.Colour[3 * e + k] = static_cast<float>(
        wa + wb > 0 ? (wa * a.Colour[k] + wb * b.Colour[k]) / (wa + wb)
                    : (1.0 - f) * a.Colour[k] + f * b.Colour[k]);
    }
  }
  return true;
}

std::vector<Material> MaterialsFromList(const std::vector<double>& list)
{
  std::vector<Material> materials(list.size() / 5);
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    const double* d = &list[5 * m];
    materials[m].Value = d[0];
    for (int k = 0; k < 3; ++k)
    {
      materials[m].Colour[k] = static_cast<float>(std::clamp(d[1 + k], 0.0, 1.0));
    }
    materials[m].Opacity = static_cast<float>(d[4]);
  }
  return materials;
}

bool MaterialTableOverMaterials(const std::vector<Material>& materials, int entries,
                                TransferTable& table, std::string& error)
{
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Material& m : materials)
  {
    lo = std::min(lo, m.Value);
    hi = std::max(hi, m.Value);
  }
  return MaterialTable(materials, lo, hi, entries, table, error);
}

namespace
{
using Triangle = std::array<std::size_t, 3>;
using Edge = std::pair<std::size_t, std::size_t>;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

/// The materials' centres in the unit square of the table's rectangle; false, with `error`, for
/// a non-finite centre, an opacity outside 0..1 or two materials on one centre.
bool UnitCentres(const std::vector<Material2>& materials, const double minimum[2],
                 const double maximum[2], std::vector<Eigen::Vector2d>& c, std::string& error)
{
  const std::size_t n = materials.size();
  c.resize(n);
  for (std::size_t m = 0; m < n; ++m)
  {
    const Material2& mat = materials[m];
    if (!std::isfinite(mat.Value[0] + mat.Value[1]) || !(mat.Opacity >= 0.0f && mat.Opacity <= 1.0f))
    {
      error = "two-variable materials need finite centres and opacities between 0 and 1";
      return false;
    }
    for (int a = 0; a < 2; ++a)
    {
      c[m](a) = (mat.Value[a] - minimum[a]) / (maximum[a] - minimum[a]);
    }
    for (std::size_t o = 0; o < m; ++o)
    {
      if ((c[o] - c[m]).norm() < 1e-9)
      {
        error = "two two-variable materials share one centre; give each its own";
        return false;
      }
    }
  }
  return true;
}

/// Delaunay triangles by the empty-circumcircle test (a handful of materials), on centres moved
/// by a millionth in distinct directions: four centres on one circle (a rectangle of materials)
/// then give one of the two triangulations, not both overlapping.
std::vector<Triangle> DelaunayTriangles(const std::vector<Eigen::Vector2d>& c)
{
  const std::size_t n = c.size();
  std::vector<Eigen::Vector2d> moved(n);
  for (std::size_t m = 0; m < n; ++m)
  {
    const double angle = 2.399963229728653 * static_cast<double>(m + 1); // the golden angle
    moved[m] = c[m] + 1e-6 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  std::vector<Triangle> triangles;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k)
      {
        const Eigen::Vector2d ab = moved[j] - moved[i], ac = moved[k] - moved[i];
        const double d = 2.0 * Cross(ab, ac);
        if (std::abs(Cross(c[j] - c[i], c[k] - c[i])) < 1e-9)
        {
          continue; // collinear
        }
        const Eigen::Vector2d centre =
          moved[i] + Eigen::Vector2d(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                                 ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d;
        const double r2 = (moved[i] - centre).squaredNorm();
        bool empty = true;
        for (std::size_t o = 0; o < n && empty; ++o)
        {
          empty = o == i || o == j || o == k || (moved[o] - centre).squaredNorm() > r2;
        }
        if (empty)
        {
          triangles.push_back({ i, j, k });
        }
      }
  return triangles;
}

/// The border: the triangles' edges (the nearest point of the triangulation to a point outside
/// it lies on one), or, for centres on one line, consecutive centres along it.
std::vector<Edge> BorderEdges(const std::vector<Eigen::Vector2d>& c,
                              const std::vector<Triangle>& triangles)
{
  const std::size_t n = c.size();
  std::vector<Edge> edges;
  for (const auto& t : triangles)
  {
    edges.push_back({ t[0], t[1] });
    edges.push_back({ t[1], t[2] });
    edges.push_back({ t[0], t[2] });
  }
  if (triangles.empty())
  {
    std::vector<std::size_t> order(n);
    for (std::size_t m = 0; m < n; ++m)
    {
      order[m] = m;
    }
    const Eigen::Vector2d axis = (c[1] - c[0]).normalized();
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return c[a].dot(axis) < c[b].dot(axis); });
    for (std::size_t m = 0; m + 1 < n; ++m)
    {
      edges.push_back({ order[m], order[m + 1] });
    }
  }
  return edges;
}

/// Each material's fraction at x (unit square): barycentric in the triangle that holds x, or
/// along the border edge nearest to x.
void MaterialFractions(const Eigen::Vector2d& x, const std::vector<Eigen::Vector2d>& c,
                       const std::vector<Triangle>& triangles, const std::vector<Edge>& edges,
                       std::vector<double>& fraction)
{
  std::fill(fraction.begin(), fraction.end(), 0.0);
  for (const auto& t : triangles)
  {
    const Eigen::Vector2d ab = c[t[1]] - c[t[0]], ac = c[t[2]] - c[t[0]], ax = x - c[t[0]];
    const double d = Cross(ab, ac);
    const double wb = Cross(ax, ac) / d, wc = Cross(ab, ax) / d, wa = 1.0 - wb - wc;
    if (wa >= -1e-12 && wb >= -1e-12 && wc >= -1e-12)
    {
      fraction[t[0]] = std::max(0.0, wa);
      fraction[t[1]] = std::max(0.0, wb);
      fraction[t[2]] = std::max(0.0, wc);
      return;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& edge : edges)
  {
    const Eigen::Vector2d ab = c[edge.second] - c[edge.first];
    const double f = std::clamp((x - c[edge.first]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double distance = (c[edge.first] + f * ab - x).squaredNorm();
    if (distance < best)
    {
      best = distance;
      std::fill(fraction.begin(), fraction.end(), 0.0);
      fraction[edge.first] = 1.0 - f;
      fraction[edge.second] += f;
    }
  }
}

/// Entry `at` of the table: the materials' opacities mixed by their fractions, and their colours
/// weighted by opacity (by the fractions alone where all are transparent).
void SetEntry(const std::vector<Material2>& materials, const std::vector<double>& fraction,
              std::size_t at, TransferTable2& table)
{
  double opacity = 0.0, colour[3] = { 0.0, 0.0, 0.0 }, plain[3] = { 0.0, 0.0, 0.0 };
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    const double w = fraction[m] * materials[m].Opacity;
    opacity += w;
    for (int k = 0; k < 3; ++k)
    {
      colour[k] += w * materials[m].Colour[k];
      plain[k] += fraction[m] * materials[m].Colour[k];
    }
  }
  table.Opacity[at] = static_cast<float>(opacity);
  for (int k = 0; k < 3; ++k)
  {
    table.Colour[3 * at + k] = static_cast<float>(opacity > 0 ? colour[k] / opacity : plain[k]);
  }
}
} // namespace

bool MaterialTable2(const std::vector<Material2>& materials, const double minimum[2],
                    const double maximum[2], int entries, TransferTable2& table, std::string& error)
{
  const std::size_t n = materials.size();
  if (n < 2 || entries < 2 || !(maximum[0] > minimum[0]) || !(maximum[1] > minimum[1]) ||
      !std::isfinite(minimum[0] + minimum[1] + maximum[0] + maximum[1]))
  {
    error = "a two-variable classification needs two or more materials and a rectangle of the two "
            "values";
    return false;
  }
  // Triangulate the centres in the unit square of the table's rectangle, and find their border.
  std::vector<Eigen::Vector2d> c;
  if (!UnitCentres(materials, minimum, maximum, c, error))
  {
    return false;
  }
  const std::vector<Triangle> triangles = DelaunayTriangles(c);
  const std::vector<Edge> edges = BorderEdges(c, triangles);

  // Mix the materials at every entry of the table.
  table = TransferTable2();
  for (int a = 0; a < 2; ++a)
  {
    table.Minimum[a] = minimum[a];
    table.Maximum[a] = maximum[a];
  }
  table.Entries = entries;
  const std::size_t count = static_cast<std::size_t>(entries) * entries;
  table.Colour.resize(3 * count);
  table.Opacity.resize(count);
  std::vector<double> fraction(n);
  for (int e1 = 0; e1 < entries; ++e1)
  {
    for (int e0 = 0; e0 < entries; ++e0)
    {
      const Eigen::Vector2d x(e0 / (entries - 1.0), e1 / (entries - 1.0));
      MaterialFractions(x, c, triangles, edges, fraction);
      SetEntry(materials, fraction, static_cast<std::size_t>(e1) * entries + e0, table);
    }
  }
  return true;
}

std::vector<Material2> Materials2FromList(const std::vector<double>& list)
{
  std::vector<Material2> materials(list.size() / 6);
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    const double* d = &list[6 * m];
    materials[m].Value[0] = d[0];
    materials[m].Value[1] = d[1];
    for (int k = 0; k < 3; ++k)
    {
      materials[m].Colour[k] = static_cast<float>(std::clamp(d[2 + k], 0.0, 1.0));
    }
    materials[m].Opacity = static_cast<float>(d[5]);
  }
  return materials;
}

bool MaterialTable2OverData(const std::vector<Material2>& materials, const double dataRange[2][2],
                            int entries, TransferTable2& table, std::string& error)
{
  double lo[2], hi[2];
  for (int a = 0; a < 2; ++a)
  {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
    for (const Material2& m : materials)
    {
      lo[a] = std::min(lo[a], m.Value[a]);
      hi[a] = std::max(hi[a], m.Value[a]);
    }
    lo[a] = std::min(lo[a], dataRange[a][0]);
    hi[a] = std::max(hi[a], dataRange[a][1]);
  }
  return MaterialTable2(materials, lo, hi, entries, table, error);
}
} // namespace af
