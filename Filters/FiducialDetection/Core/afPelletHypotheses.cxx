#include "afPelletHypotheses.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace af
{
namespace
{
double Cross(const Vec2& a, const Vec2& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

bool InsideTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c)
{
  const double d1 = Cross(b - a, p - a), d2 = Cross(c - b, p - b), d3 = Cross(a - c, p - c);
  return (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
}

/// Order four points cyclically around their centroid; false when they are not in convex position.
bool ConvexCyclicOrder(const std::array<Vec2, 4>& p, std::array<int, 4>& order)
{
  for (int i = 0; i < 4; ++i)
  {
    if (InsideTriangle(p[i], p[(i + 1) % 4], p[(i + 2) % 4], p[(i + 3) % 4]))
    {
      return false;
    }
  }
  const Vec2 centre = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  std::array<double, 4> angle;
  for (int i = 0; i < 4; ++i)
  {
    angle[i] = std::atan2(p[i].y() - centre.y(), p[i].x() - centre.x());
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return angle[a] < angle[b]; });
  return true;
}

/// H with H [a b 1]^T ~ [x y 1]^T for four pairs, scaled so that w > 0 at the four points; false
/// when degenerate or when the points would lie on both sides of the source (w of mixed sign).
bool Homography(const std::array<Vec2, 4>& plane, const std::array<Vec2, 4>& image, Mat3& H)
{
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i)
  {
    const double a = plane[i].x(), c = plane[i].y(), x = image[i].x(), y = image[i].y();
    A.row(2 * i) << a, c, 1, 0, 0, 0, -x * a, -x * c;
    A.row(2 * i + 1) << 0, 0, 0, a, c, 1, -y * a, -y * c;
    b[2 * i] = x;
    b[2 * i + 1] = y;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (!lu.isInvertible())
  {
    return false;
  }
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  if (!h.allFinite())
  {
    return false;
  }
  H << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], 1.0;
  int positive = 0;
  for (int i = 0; i < 4; ++i)
  {
    positive += H.row(2).dot(Vec3(plane[i].x(), plane[i].y(), 1.0)) > 0 ? 1 : 0;
  }
  if (positive != 0 && positive != 4)
  {
    return false;
  }
  if (positive == 0)
  {
    H = -H;
  }
  return true;
}

/// Pixel of a pellet at plane coordinates (a, b, height) under x ~ H [a b 1]^T + height m; false
/// behind the source.
bool Predict(const Mat3& H, const Vec3& m, const Vec3& abh, Vec2& x)
{
  const Vec3 q = H * Vec3(abh.x(), abh.y(), 1.0) + abh.z() * m;
  if (!(q.z() > 0))
  {
    return false;
  }
  x = Vec2(q.x() / q.z(), q.y() / q.z());
  return true;
}

/// The basis's blob orders: 4 rotations x 2 directions of a convex basis, else all 24.
std::vector<std::array<int, 4>> BasisPermutations(bool convex)
{
  std::vector<std::array<int, 4>> permutations;
  if (convex)
  {
    for (int direction : { 1, -1 })
    {
      for (int rotation = 0; rotation < 4; ++rotation)
      {
        std::array<int, 4> perm;
        for (int k = 0; k < 4; ++k)
        {
          perm[k] = ((rotation + direction * k) % 4 + 4) % 4;
        }
        permutations.push_back(perm);
      }
    }
    return permutations;
  }
  std::array<int, 4> perm{ { 0, 1, 2, 3 } };
  do
  {
    permutations.push_back(perm);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return permutations;
}

/// Pairs of off-plate pellets to fix m: the farthest apart, and the farthest pair disjoint from
/// it (so that one missing pellet leaves one pair); with fewer than 4, every pair.
std::vector<std::pair<int, int>> OffPlatePairs(const std::vector<FramePellet>& pellets,
                                               const std::vector<int>& off)
{
  std::vector<std::pair<double, std::pair<int, int>>> all;
  for (std::size_t a = 0; a < off.size(); ++a)
  {
    for (std::size_t b = a + 1; b < off.size(); ++b)
    {
      all.push_back(
        { (pellets[off[a]].Position - pellets[off[b]].Position).norm(), { off[a], off[b] } });
    }
  }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<std::pair<int, int>> pairs;
  if (all.empty())
  {
    return pairs;
  }
  pairs.push_back(all.front().second);
  const std::pair<int, int> f = pairs.front();
  for (std::size_t k = 1; k < all.size(); ++k)
  {
    const std::pair<int, int>& c = all[k].second;
    const bool disjoint =
      c.first != f.first && c.first != f.second && c.second != f.first && c.second != f.second;
    if (off.size() < 4 || disjoint)
    {
      pairs.push_back(c);
      if (off.size() >= 4)
      {
        break;
      }
    }
  }
  return pairs;
}

/// What one plate's search shares (normalised pixel and frame coordinates).
struct Search
{
  const std::vector<Vec2>& Blobs; ///< normalised
  const std::vector<Vec3>& Abh;   ///< plane coordinates of every pellet, normalised
  const PlateBasis& Plate;
  const HypothesisSearch& Params;
  double Gate; ///< normalised
  int Candidates;
  HypothesisSet& Hypotheses;
  int& BestCount;
  long long Scored = 0;
};

/// Blob xa as off-plate pellet A (plane coordinates A, qa = H [a b 1]): its two equations in m,
/// h_A (m0 - u m2) = u qa2 - qa0 and h_A (m1 - v m2) = v qa2 - qa1 (G m = g), and the line in the
/// image that pellet B's blob must then lie on (B's image qb + h_B m, m on a line); false when
/// they do not fix one.
struct OffPlateLine
{
  Eigen::Matrix<double, 2, 3> G;
  Eigen::Vector2d g;
  Vec3 Line;       ///< homogeneous image line
  double Norm = 0; ///< of the line's normal
};

bool LineOfSecondPellet(const Vec3& A, const Vec3& B, const Vec2& xa, const Vec3& qa,
                        const Vec3& qb, OffPlateLine& l)
{
  l.G << A.z(), 0, -xa.x() * A.z(), 0, A.z(), -xa.y() * A.z();
  l.g = Eigen::Vector2d(xa.x() * qa.z() - qa.x(), xa.y() * qa.z() - qa.y());
  const Eigen::Matrix2d GGt = l.G * l.G.transpose();
  if (!(std::abs(GGt.determinant()) > 0))
  {
    return false;
  }
  const Vec3 particular = l.G.transpose() * (GGt.inverse() * l.g);
  const Vec3 along = Vec3(l.G.row(0).transpose()).cross(Vec3(l.G.row(1).transpose()));
  l.Line = (qb + B.z() * particular).cross(B.z() * along);
  l.Norm = l.Line.head<2>().norm();
  return l.Norm > 0;
}

/// m from both off-plate pellets' blobs (4 equations, 3 unknowns); false when they leave it
/// undetermined.
bool SolveOffPlate(const OffPlateLine& l, const Vec3& B, const Vec2& xb, const Vec3& qb, Vec3& m)
{
  Eigen::Matrix<double, 4, 3> J;
  Eigen::Vector4d r;
  J.topRows<2>() = l.G;
  J.bottomRows<2>() << B.z(), 0, -xb.x() * B.z(), 0, B.z(), -xb.y() * B.z();
  r << l.g, xb.x() * qb.z() - qb.x(), xb.y() * qb.z() - qb.y();
  const Mat3 normal = J.transpose() * J;
  if (!(std::abs(normal.determinant()) > 1e-12 * std::pow(normal.trace(), 3)))
  {
    return false;
  }
  m = normal.inverse() * (J.transpose() * r);
  return true;
}

/// The hypothesis of camera (H, m) with the basis on `blobOfBasis` and the pair's pellets on
/// blobs j0 and j1 (predicted at pa and pb): every other pellet predicted and given the nearest
/// free blob, scored, and kept if it is among the best.
void ScoreHypothesis(Search& s, const Mat3& H, const Vec3& m, const std::array<int, 4>& blobOfBasis,
                     const std::pair<int, int>& pair, int j0, int j1, const Vec2& pa,
                     const Vec2& pb)
{
  const std::vector<Vec2>& blobs = s.Blobs;
  const std::size_t n = s.Abh.size();
  std::vector<int> blobOfPellet(n, -1);
  std::vector<char> used(blobs.size(), 0);
  for (int k = 0; k < 4; ++k)
  {
    blobOfPellet[s.Plate.Basis[k]] = blobOfBasis[k];
    used[blobOfBasis[k]] = 1;
  }
  blobOfPellet[pair.first] = j0;
  blobOfPellet[pair.second] = j1;
  used[j0] = used[j1] = 1;
  std::vector<Vec2> predicted(n, Vec2::Zero());
  std::vector<bool> predictable(n, false);
  for (std::size_t k = 0; k < n; ++k)
  {
    predictable[k] = Predict(H, m, s.Abh[k], predicted[k]);
  }
  HypothesisScore score;
  score.SquaredError = (pa - blobs[j0]).squaredNorm() + (pb - blobs[j1]).squaredNorm() +
    AssignNearest(predicted, predictable, blobs, s.Gate, blobOfPellet, used);
  score.Matched = static_cast<int>(
    std::count_if(blobOfPellet.begin(), blobOfPellet.end(), [](int b) { return b >= 0; }));
  if (score.Matched < s.Params.MinimumMatches || score.Matched + 1 < s.BestCount)
  {
    return;
  }
  s.BestCount = std::max(s.BestCount, score.Matched);
  HypothesisScore& stored = s.Hypotheses[blobOfPellet];
  if (score.Matched > stored.Matched ||
      (score.Matched == stored.Matched && score.SquaredError < stored.SquaredError))
  {
    stored = score;
  }
}

/// Hypotheses with the basis on `blobOfBasis` (homography H): every off-plate pair on two more
/// blobs, every pellet predicted and matched.
void ScorePlacement(Search& s, const Mat3& H, const std::array<int, 4>& blobOfBasis,
                    const std::vector<std::pair<int, int>>& pairs)
{
  const std::vector<Vec2>& blobs = s.Blobs;
  const auto inBasis = [&](int j)
  { return std::find(blobOfBasis.begin(), blobOfBasis.end(), j) != blobOfBasis.end(); };
  for (const auto& pair : pairs)
  {
    const Vec3& A = s.Abh[pair.first];
    const Vec3& B = s.Abh[pair.second];
    const Vec3 qa = H * Vec3(A.x(), A.y(), 1.0), qb = H * Vec3(B.x(), B.y(), 1.0);
    for (int j0 = 0; j0 < s.Candidates; ++j0)
    {
      OffPlateLine line;
      if (inBasis(j0) || !LineOfSecondPellet(A, B, blobs[j0], qa, qb, line))
      {
        continue;
      }
      for (int j1 = 0; j1 < s.Candidates; ++j1)
      {
        const Vec2& xb = blobs[j1];
        if (j1 == j0 || inBasis(j1) ||
            std::abs(line.Line.dot(Vec3(xb.x(), xb.y(), 1.0))) > s.Gate * line.Norm)
        {
          continue;
        }
        ++s.Scored;
        Vec3 m;
        Vec2 pa, pb;
        if (!SolveOffPlate(line, B, xb, qb, m) || !Predict(H, m, A, pa) || !Predict(H, m, B, pb) ||
            (pa - blobs[j0]).norm() > s.Gate || (pb - xb).norm() > s.Gate)
        {
          continue;
        }
        ScoreHypothesis(s, H, m, blobOfBasis, pair, j0, j1, pa, pb);
      }
    }
  }
}

/// The blobs about the first `candidates` blobs' centroid, divided by their mean distance from it
/// (`imageScale`, at least 1e-9).
std::vector<Vec2> NormalisedBlobs(const std::vector<Vec2>& blobsIn, int candidates,
                                  double& imageScale)
{
  Vec2 imageCentre = Vec2::Zero();
  for (int b = 0; b < candidates; ++b)
  {
    imageCentre += blobsIn[b] / candidates;
  }
  imageScale = 0.0;
  for (int b = 0; b < candidates; ++b)
  {
    imageScale += (blobsIn[b] - imageCentre).norm() / candidates;
  }
  imageScale = std::max(imageScale, 1e-9);
  std::vector<Vec2> blobs(blobsIn.size());
  for (std::size_t b = 0; b < blobsIn.size(); ++b)
  {
    blobs[b] = (blobsIn[b] - imageCentre) / imageScale;
  }
  return blobs;
}

/// The pellets' mean distance from their centroid, mm.
double FrameScale(const std::vector<FramePellet>& pellets)
{
  const std::size_t n = pellets.size();
  Vec3 frameCentre = Vec3::Zero();
  for (const FramePellet& pellet : pellets)
  {
    frameCentre += pellet.Position / static_cast<double>(n);
  }
  double frameScale = 0.0;
  for (const FramePellet& pellet : pellets)
  {
    frameScale += (pellet.Position - frameCentre).norm() / static_cast<double>(n);
  }
  return frameScale;
}

/// Every pellet's plane coordinates (a, b, height) on `plate`, divided by `frameScale`, and in
/// `off` the pellets off the plate's plane.
std::vector<Vec3> PlaneCoordinates(const std::vector<FramePellet>& pellets, const PlateBasis& plate,
                                   double frameScale, std::vector<int>& off)
{
  const std::size_t n = pellets.size();
  std::vector<Vec3> abh(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec3 r = pellets[i].Position - plate.Centre;
    abh[i] = Vec3(r.dot(plate.E1), r.dot(plate.E2), r.dot(plate.Normal)) / frameScale;
    if (std::abs(abh[i].z()) > 1e-3)
    {
      off.push_back(static_cast<int>(i));
    }
  }
  return abh;
}

/// What every quadrilateral of blobs is tried as: the basis's plane coordinates and its longest
/// side (mm), the blob orders the plate allows, the off-plate pairs, and the image's scale.
struct BasisPlacement
{
  std::array<Vec2, 4> Plane;
  double LongestMm = 0.0;
  std::vector<std::array<int, 4>> Permutations;
  std::vector<std::pair<int, int>> Pairs;
  double ImageScale = 1.0;
};

/// The placement of `plate`'s basis: its pellets' plane coordinates from `abh` and its longest
/// side in frame mm.
BasisPlacement PlacementOfBasis(const std::vector<FramePellet>& pellets, const PlateBasis& plate,
                                const std::vector<Vec3>& abh,
                                const std::vector<std::pair<int, int>>& pairs, double imageScale)
{
  BasisPlacement basis;
  for (int k = 0; k < 4; ++k)
  {
    basis.Plane[k] = abh[plate.Basis[k]].head<2>();
    for (int l = k + 1; l < 4; ++l)
    {
      basis.LongestMm =
        std::max(basis.LongestMm,
                 (pellets[plate.Basis[k]].Position - pellets[plate.Basis[l]].Position).norm());
    }
  }
  basis.Permutations = BasisPermutations(plate.Convex);
  basis.Pairs = pairs;
  basis.ImageScale = imageScale;
  return basis;
}

/// Hypotheses with the plate's basis on the blobs `quad`: in cyclic order when the basis is
/// convex, and when the quadrilateral's size fits the plate's scale bounds.
void TryQuadrilateral(Search& s, const BasisPlacement& basis, const std::array<int, 4>& quad)
{
  const std::vector<Vec2>& blobs = s.Blobs;
  const HypothesisSearch& params = s.Params;
  const std::array<Vec2, 4> q{ { blobs[quad[0]], blobs[quad[1]], blobs[quad[2]], blobs[quad[3]] } };
  std::array<int, 4> order{ { 0, 1, 2, 3 } };
  if (s.Plate.Convex && !ConvexCyclicOrder(q, order))
  {
    return;
  }
  // The plate's size in the image bounds its scale (a tilt only shrinks it).
  double longest = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    for (int l = k + 1; l < 4; ++l)
    {
      longest = std::max(longest, (q[k] - q[l]).norm() * basis.ImageScale);
    }
  }
  if ((params.MaximumPixelsPerMm > 0 &&
       longest > 1.25 * params.MaximumPixelsPerMm * basis.LongestMm) ||
      (params.MinimumPixelsPerMm > 0 &&
       longest < 0.25 * params.MinimumPixelsPerMm * basis.LongestMm))
  {
    return;
  }
  for (const std::array<int, 4>& perm : basis.Permutations)
  {
    std::array<Vec2, 4> image;
    std::array<int, 4> blobOfBasis;
    for (int k = 0; k < 4; ++k)
    {
      blobOfBasis[k] = quad[order[perm[k]]];
      image[k] = blobs[blobOfBasis[k]];
    }
    Mat3 H;
    if (Homography(basis.Plane, image, H))
    {
      ScorePlacement(s, H, blobOfBasis, basis.Pairs);
    }
  }
}
} // namespace

std::vector<PlateBasis> FindPlateBases(const std::vector<FramePellet>& pellets)
{
  std::map<std::string, std::vector<int>> byPlate;
  for (std::size_t i = 0; i < pellets.size(); ++i)
  {
    byPlate[pellets[i].Plate].push_back(static_cast<int>(i));
  }
  std::vector<PlateBasis> plates;
  for (const auto& entry : byPlate)
  {
    const std::vector<int>& members = entry.second;
    if (members.size() < 4)
    {
      continue;
    }
    PlateBasis plate;
    plate.Name = entry.first;
    for (int i : members)
    {
      plate.Centre += pellets[i].Position / static_cast<double>(members.size());
    }
    Mat3 scatter = Mat3::Zero();
    for (int i : members)
    {
      const Vec3 r = pellets[i].Position - plate.Centre;
      scatter += r * r.transpose();
    }
    // Principal axes, largest spread first: the plate's plane and its normal.
    const Eigen::SelfAdjointEigenSolver<Mat3> eigen(scatter);
    const Vec3 spread = eigen.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
    if (!(spread[1] > 1e-6 * spread[0]) || spread[2] > 1e-3 * spread[0])
    {
      continue; // on a line, or not in one plane
    }
    plate.E1 = eigen.eigenvectors().col(2);
    plate.E2 = eigen.eigenvectors().col(1);
    plate.Normal = plate.E1.cross(plate.E2);
    double bestArea = 0.0;
    const std::size_t m = members.size();
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = a + 1; b < m; ++b)
        for (std::size_t c = b + 1; c < m; ++c)
          for (std::size_t d = c + 1; d < m; ++d)
          {
            const std::array<int, 4> pick{ { members[a], members[b], members[c], members[d] } };
            std::array<Vec2, 4> q;
            for (int k = 0; k < 4; ++k)
            {
              const Vec3 r = pellets[pick[k]].Position - plate.Centre;
              q[k] = Vec2(r.dot(plate.E1), r.dot(plate.E2));
            }
            std::array<int, 4> order;
            if (!ConvexCyclicOrder(q, order))
            {
              continue;
            }
            double area = 0.0;
            for (int k = 0; k < 4; ++k)
            {
              area += 0.5 * Cross(q[order[k]], q[order[(k + 1) % 4]]);
            }
            if (std::abs(area) > bestArea)
            {
              bestArea = std::abs(area);
              for (int k = 0; k < 4; ++k)
              {
                plate.Basis[k] = pick[order[k]];
              }
            }
          }
    if (!(bestArea > 0))
    {
      // No four in convex position: keep four and try every order.
      std::copy(members.begin(), members.begin() + 4, plate.Basis.begin());
      plate.Convex = false;
    }
    plates.push_back(plate);
  }
  return plates;
}

double AssignNearest(const std::vector<Vec2>& predicted, const std::vector<bool>& predictable,
                     const std::vector<Vec2>& blobs, double gate, std::vector<int>& blobOfPellet,
                     std::vector<char>& blobUsed)
{
  struct Pair
  {
    double D2;
    int Pellet, Blob;
  };
  std::vector<Pair> pairs;
  const double gate2 = gate * gate;
  for (std::size_t p = 0; p < predicted.size(); ++p)
  {
    if (blobOfPellet[p] >= 0 || !predictable[p])
    {
      continue;
    }
    for (std::size_t b = 0; b < blobs.size(); ++b)
    {
      const double d2 = (blobs[b] - predicted[p]).squaredNorm();
      if (!blobUsed[b] && d2 <= gate2)
      {
        pairs.push_back({ d2, static_cast<int>(p), static_cast<int>(b) });
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.D2 < b.D2; });
  double sse = 0.0;
  for (const Pair& pr : pairs)
  {
    if (blobOfPellet[pr.Pellet] < 0 && !blobUsed[pr.Blob])
    {
      blobOfPellet[pr.Pellet] = pr.Blob;
      blobUsed[pr.Blob] = 1;
      sse += pr.D2;
    }
  }
  return sse;
}

long long EnumerateHypotheses(const std::vector<Vec2>& blobsIn,
                              const std::vector<FramePellet>& pellets, const PlateBasis& plate,
                              const HypothesisSearch& params, HypothesisSet& hypotheses,
                              int& bestCount)
{
  const std::size_t n = pellets.size();
  const int candidates = static_cast<int>(
    std::min(blobsIn.size(), static_cast<std::size_t>(std::max(0, params.Candidates))));
  if (n == 0 || candidates < 4)
  {
    return 0;
  }

  // Normalise: pixels about the candidates' centroid, frame mm about the pellets' centroid.
  double imageScale = 0.0;
  const std::vector<Vec2> blobs = NormalisedBlobs(blobsIn, candidates, imageScale);
  const double frameScale = FrameScale(pellets);
  if (!(frameScale > 0))
  {
    return 0;
  }

  // Plane coordinates (a, b, height) of every pellet; the off-plate ones fix m.
  std::vector<int> off;
  const std::vector<Vec3> abh = PlaneCoordinates(pellets, plate, frameScale, off);
  const std::vector<std::pair<int, int>> pairs = OffPlatePairs(pellets, off);
  if (pairs.empty())
  {
    return 0;
  }
  const BasisPlacement basis = PlacementOfBasis(pellets, plate, abh, pairs, imageScale);

  // Every quadrilateral of candidates as the basis, in every order the plate allows.
  Search search{ blobs,      abh,        plate,    params, params.Gate / imageScale,
                 candidates, hypotheses, bestCount };
  for (int i0 = 0; i0 < candidates; ++i0)
    for (int i1 = i0 + 1; i1 < candidates; ++i1)
      for (int i2 = i1 + 1; i2 < candidates; ++i2)
        for (int i3 = i2 + 1; i3 < candidates; ++i3)
        {
          TryQuadrilateral(search, basis, { { i0, i1, i2, i3 } });
        }
  return search.Scored;
}
} // namespace af
