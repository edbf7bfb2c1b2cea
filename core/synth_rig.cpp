// synth_rig.cpp — the paper-scale synthetic rig generator (synth_rig.h; docs/synth.md).
//
// [SECTION] subdivision   [SECTION] mesh helpers   [SECTION] in-betweens   [SECTION] driver selection
// [SECTION] corrective content   [SECTION] assembly
#include "core/synth_rig.h"

#include <omp.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/mesh_topology.h"
#include "core/text.h"

namespace fplay::core {

// ---- [SECTION] subdivision ---------------------------------------------------------------------------------------

Subdivision subdivideLongestEdges(const Positions& n, const Triangles& triangles, const std::vector<char>& splittable,
                                  int minVertices) {
  const int v0 = static_cast<int>(n.rows());
  if (static_cast<int>(splittable.size()) != v0)
    throw InvalidInput("subdivideLongestEdges: splittable: expected " + std::to_string(v0) + " flags, got " +
                       std::to_string(splittable.size()));
  requireTriangleIndices(triangles, v0, "subdivideLongestEdges");
  std::vector<Eigen::Vector3f> P(static_cast<std::size_t>(v0));
  for (int v = 0; v < v0; ++v) P[v] = n.row(v).transpose();
  std::vector<std::array<int, 3>> tris(static_cast<std::size_t>(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) tris[t] = {triangles(t, 0), triangles(t, 1), triangles(t, 2)};
  std::vector<char> flag(splittable);
  Subdivision s;
  while (static_cast<int>(P.size()) < minVertices) {
    // edge → incident triangles, by sorting (key, triangle)
    std::vector<std::pair<std::uint64_t, int>> et;
    et.reserve(3 * tris.size());
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = static_cast<std::uint32_t>(tris[t][k]), b = static_cast<std::uint32_t>(tris[t][(k + 1) % 3]);
        et.push_back({(static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b), static_cast<int>(t)});
      }
    std::sort(et.begin(), et.end());
    struct Cand {
      float len;
      std::uint64_t key;
      int t0, t1;
    };
    std::vector<Cand> cand;
    for (std::size_t i = 0; i < et.size();) {
      std::size_t j = i;
      while (j < et.size() && et[j].first == et[i].first) ++j;
      const int a = static_cast<int>(et[i].first >> 32), b = static_cast<int>(et[i].first & 0xffffffffu);
      if (j - i <= 2 && flag[a] && flag[b])
        cand.push_back({(P[a] - P[b]).norm(), et[i].first, et[i].second, j - i == 2 ? et[i + 1].second : -1});
      i = j;
    }
    if (cand.empty()) break;
    std::sort(cand.begin(), cand.end(), [](const Cand& x, const Cand& y) {
      return x.len != y.len ? x.len > y.len : x.key < y.key;
    });
    const std::size_t limit = std::max<std::size_t>(1, cand.size() / 4);  // longest quarter per pass
    std::vector<char> marked(tris.size(), 0);
    int done = 0;
    for (std::size_t c = 0; c < std::min(limit, cand.size()); ++c) {
      if (static_cast<int>(P.size()) >= minVertices) break;
      const Cand& e = cand[c];
      if (marked[e.t0] || (e.t1 >= 0 && marked[e.t1])) continue;
      const int a = static_cast<int>(e.key >> 32), b = static_cast<int>(e.key & 0xffffffffu);
      const int m = static_cast<int>(P.size());
      P.push_back(0.5f * (P[a] + P[b]));
      s.parents.push_back({a, b});
      flag.push_back(1);
      for (int t : {e.t0, e.t1}) {
        if (t < 0) continue;
        marked[t] = 1;
        const auto tri = tris[t];
        int k = 0;
        while (!((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a))) ++k;
        const int x = tri[k], y = tri[(k + 1) % 3], z = tri[(k + 2) % 3];
        tris[t] = {x, m, z};
        tris.push_back({m, y, z});
        marked.push_back(1);
      }
      ++done;
    }
    if (done == 0) break;
  }
  s.n.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t v = 0; v < P.size(); ++v) s.n.row(v) = P[v].transpose();
  s.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t) s.triangles.row(t) << tris[t][0], tris[t][1], tris[t][2];
  return s;
}

Eigen::MatrixXf interpolateRows(const Eigen::MatrixXf& X, int stride, const Subdivision& s) {
  if (stride < 1) throw InvalidInput("interpolateRows: stride: expected >= 1, got " + std::to_string(stride));
  const Eigen::Index v0 = s.n.rows() - static_cast<Eigen::Index>(s.parents.size());
  if (X.rows() != stride * v0)
    throw InvalidInput("interpolateRows: X: expected " + std::to_string(stride * v0) + " rows (" + std::to_string(stride) +
                       " per original vertex), got " + std::to_string(X.rows()));
  Eigen::MatrixXf Y(stride * s.n.rows(), X.cols());
  Y.topRows(X.rows()) = X;
  for (std::size_t i = 0; i < s.parents.size(); ++i) {
    const Eigen::Index m = v0 + static_cast<Eigen::Index>(i);
    Y.middleRows(stride * m, stride) =
        0.5f * (Y.middleRows(stride * s.parents[i][0], stride) + Y.middleRows(stride * s.parents[i][1], stride));
  }
  return Y;
}

namespace {

// ---- [SECTION] mesh helpers --------------------------------------------------------------------------------------

struct MeshInfo {
  VertexAdjacency vertTris;      ///< triangles incident to each vertex (mesh_topology.h)
  VertexAdjacency vertEdges;     ///< neighbours (one per edge)
  std::vector<float> restLen;    ///< parallel to vertEdges.items
  Eigen::VectorXf triArea0;      ///< neutral triangle areas
  Eigen::VectorXf vertArea0;     ///< A_v(n) = Σ incident areas / 3
  Positions normal0;             ///< neutral vertex normals
  float meanEdge = 0;
};

Eigen::Vector3f triNormal(const Positions& P, const Triangles& T, int t) {  // area-weighted (|.| = 2 area)
  const Eigen::Vector3f a = P.row(T(t, 0)), b = P.row(T(t, 1)), c = P.row(T(t, 2));
  return (b - a).cross(c - a);
}

MeshInfo meshInfo(const Positions& n, const Triangles& T) {
  const int V = static_cast<int>(n.rows()), F = static_cast<int>(T.rows());
  MeshInfo mi;
  mi.vertTris = vertexTriangles(T, V);
  mi.vertEdges = vertexNeighbours(T, V);
  double lenSum = 0;
  std::size_t lenCount = 0;
  mi.restLen.reserve(mi.vertEdges.items.size());
  for (int v = 0; v < V; ++v)
    for (int e = mi.vertEdges.offsets[v]; e < mi.vertEdges.offsets[v + 1]; ++e) {
      const float L = (n.row(v) - n.row(mi.vertEdges.items[e])).norm();
      mi.restLen.push_back(L);
      lenSum += L;
      ++lenCount;
    }
  mi.meanEdge = lenCount ? static_cast<float>(lenSum / static_cast<double>(lenCount)) : 1.0f;
  mi.triArea0.resize(F);
  mi.vertArea0 = Eigen::VectorXf::Zero(V);
  for (int t = 0; t < F; ++t) {
    mi.triArea0[t] = 0.5f * triNormal(n, T, t).norm();
    for (int k = 0; k < 3; ++k) mi.vertArea0[T(t, k)] += mi.triArea0[t] / 3.0f;
  }
  vertexNormals(n, T, mi.normal0);
  return mi;
}

bool hasKeyword(const std::string& name, std::initializer_list<const char*> keys) {
  const std::string lower = toLower(name);
  for (const char* k : keys)
    if (lower.find(k) != std::string::npos) return true;
  return false;
}

// ---- [SECTION] in-betweens ---------------------------------------------------------------------------------------

/// Keys w0 for a primary (empty: no in-betweens), and whether it is eyelid-like.
std::vector<float> inBetweenKeys(const std::string& name, bool& eyelid) {
  eyelid = hasKeyword(name, {"blink", "squint", "wide"});
  if (eyelid) return {1.0f / 3.0f, 2.0f / 3.0f};
  if (hasKeyword(name, {"jawopen"})) return {0.25f, 0.5f, 0.75f};
  if (hasKeyword(name, {"smile"})) return {0.35f, 0.7f};
  if (hasKeyword(name, {"brow", "funnel", "pucker", "roll", "stretch", "mouthclose", "puff"})) return {0.5f};
  return {};
}

struct InBetween {
  int primary;  ///< index among primaries
  float w0;
  Eigen::VectorXf column;  ///< S_w0 − w0 b, 3V
};

InBetween makeInBetween(const Eigen::MatrixXf& Bp, int c, float w0, bool eyelid, const Positions& n,
                        const MeshInfo& mi, std::mt19937& rng) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const Eigen::Index V = n.rows();
  const float kappa = eyelid ? 0.3f : 0.12f + 0.18f * u01(rng);
  // smooth lead/lag field ε_v over the target's support
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  double wsum = 0;
  for (Eigen::Index v = 0; v < V; ++v) {
    const float a = Bp.block<3, 1>(3 * v, c).norm();
    centroid += a * n.row(v).transpose();
    wsum += a;
  }
  if (wsum > 0) centroid /= static_cast<float>(wsum);
  double r2 = 0;
  for (Eigen::Index v = 0; v < V; ++v)
    r2 += Bp.block<3, 1>(3 * v, c).norm() * (n.row(v).transpose() - centroid).squaredNorm();
  const float R = wsum > 0 ? static_cast<float>(std::sqrt(r2 / wsum)) + 1e-6f : 1.0f;
  Eigen::Vector3f dir(u01(rng) - 0.5f, u01(rng) - 0.5f, u01(rng) - 0.5f);
  dir = dir.norm() > 0 ? dir.normalized() : Eigen::Vector3f::UnitX();
  const float phase = 6.2831853f * u01(rng);
  InBetween ib{c, w0, Eigen::VectorXf::Zero(3 * V)};
  const float arc = 4.0f * w0 * (1.0f - w0) * kappa, lag = std::sin(3.14159265f * w0);
  for (Eigen::Index v = 0; v < V; ++v) {
    const Eigen::Vector3f b = Bp.block<3, 1>(3 * v, c);
    const float bn = b.norm();
    if (bn == 0.0f) continue;
    Eigen::Vector3f nu = mi.normal0.row(v).transpose();
    nu -= nu.dot(b / bn) * (b / bn);
    const float nl = nu.norm();
    nu = nl > 1e-6f ? Eigen::Vector3f(nu / nl) : Eigen::Vector3f::Zero();
    const float eps = 0.25f * std::sin(3.14159265f * (n.row(v).transpose() - centroid).dot(dir) / R + phase);
    ib.column.segment<3>(3 * v) = arc * bn * nu + lag * eps * b;
  }
  return ib;
}

// ---- [SECTION] driver selection ----------------------------------------------------------------------------------

/// "eyeLookIn_L" → ("eyeLook", "In", "_L"); direction "" when the stem has no direction word at its end.
std::tuple<std::string, std::string, std::string> splitDirection(const std::string& name) {
  std::string stem = name, side;
  if (stem.size() > 2 && (stem.compare(stem.size() - 2, 2, "_L") == 0 || stem.compare(stem.size() - 2, 2, "_R") == 0)) {
    side = stem.substr(stem.size() - 2);
    stem.resize(stem.size() - 2);
  }
  for (const char* d : {"Left", "Right", "In", "Out", "Up", "Down"}) {
    const std::string ds(d);
    if (stem.size() > ds.size() && stem.compare(stem.size() - ds.size(), ds.size(), ds) == 0)
      return {stem.substr(0, stem.size() - ds.size()), ds, side};
  }
  return {stem, "", side};
}

bool antagonists(const std::string& a, const std::string& b) {
  const auto [sa, da, la] = splitDirection(a);
  const auto [sb, db, lb] = splitDirection(b);
  return !da.empty() && !db.empty() && da != db && sa == sb && la == lb;
}

/// A driver: a primary (ib < 0) or in-between ib of that primary.
struct Driver {
  int primary;
  int ib;
};

// ---- [SECTION] corrective content --------------------------------------------------------------------------------

/// The overlap mask of a driver set: m_v = clamp(g_v / (0.5 max g), 0, 1), g_v = (Π_i a_iv / max a_i)^{1/|S|};
/// support = the vertices with m_v >= 1e-3. Empty support when the drivers do not overlap.
struct OverlapMask {
  std::vector<float> mask;
  std::vector<int> support;
};

OverlapMask overlapMask(const std::vector<const float*>& shapes, int V) {
  const int m = static_cast<int>(shapes.size());
  std::vector<float> maxA(m, 0.0f);
  for (int i = 0; i < m; ++i)
    for (int v = 0; v < V; ++v) maxA[i] = std::max(maxA[i], Eigen::Map<const Eigen::Vector3f>(shapes[i] + 3 * v).norm());
  Eigen::VectorXf g = Eigen::VectorXf::Zero(V);
  for (int v = 0; v < V; ++v) {
    double p = 1.0;
    for (int i = 0; i < m; ++i)
      p *= maxA[i] > 0 ? Eigen::Map<const Eigen::Vector3f>(shapes[i] + 3 * v).norm() / maxA[i] : 0.0f;
    g[v] = static_cast<float>(std::pow(p, 1.0 / m));
  }
  OverlapMask om;
  om.mask.assign(static_cast<std::size_t>(V), 0.0f);
  const float gmax = V > 0 ? g.maxCoeff() : 0.0f;
  if (!(gmax > 0)) return om;
  for (int v = 0; v < V; ++v) {
    const float mv = std::min(1.0f, g[v] / (0.5f * gmax));
    if (mv >= 1e-3f) {
      om.mask[v] = mv;
      om.support.push_back(v);
    }
  }
  return om;
}

/// Six seeded plane waves: w(x) = Σ_k a_k sin(ω_k·x + φ_k) d_k, |ω_k| = 2π/λ_k with λ_k in [λmin, λmax], d_k and
/// the directions of ω_k random unit vectors, a_k in [0.5, 1] scaled so the field's mean squared norm is 1.
struct Waves {
  std::array<Eigen::Vector3f, 6> omega, dir;
  std::array<float, 6> amp{}, phase{};

  Eigen::Vector3f at(const Eigen::Vector3f& x) const {
    Eigen::Vector3f w = Eigen::Vector3f::Zero();
    for (std::size_t k = 0; k < amp.size(); ++k) w += amp[k] * std::sin(omega[k].dot(x) + phase[k]) * dir[k];
    return w;
  }
};

Eigen::Vector3f randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (;;) {
    const Eigen::Vector3f d(g(rng), g(rng), g(rng));
    if (d.norm() > 1e-3f) return d.normalized();
  }
}

Waves randomWaves(std::mt19937& rng, float lambdaMin, float lambdaMax) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Waves w;
  double sq = 0;
  for (std::size_t k = 0; k < w.amp.size(); ++k) {
    const float lambda = lambdaMin + (lambdaMax - lambdaMin) * u01(rng);
    w.omega[k] = (6.2831853f / lambda) * randomUnit(rng);
    w.dir[k] = randomUnit(rng);
    w.amp[k] = 0.5f + 0.5f * u01(rng);
    w.phase[k] = 6.2831853f * u01(rng);
    sq += 0.5 * w.amp[k] * w.amp[k];  // mean of sin² = 1/2; independent waves
  }
  for (float& a : w.amp) a = static_cast<float>(a / std::sqrt(sq));
  return w;
}

// Sculpted realism (synth_rig.h): detail of primaries and in-betweens, ρ and wavelengths in mean edge lengths.
constexpr float kDetailRho = 0.2f, kDetailLambdaMin = 3.0f, kDetailLambdaMax = 10.0f;
// Sculpted correctives: wrinkle amplitude relative to ‖D_v‖, wrinkle wavelengths, strokes.
constexpr float kWrinkleRho = 0.15f, kWrinkleLambdaMin = 2.0f, kWrinkleLambdaMax = 5.0f;

/// b_v += ρ ‖b_v‖ w(n_v) for every vertex of the 3V column `col` (the detail scales with the target's own motion).
void addSculptedDetail(float* col, const Positions& n, float edge, std::mt19937& rng) {
  const Waves w = randomWaves(rng, kDetailLambdaMin * edge, kDetailLambdaMax * edge);
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    Eigen::Map<Eigen::Vector3f> b(col + 3 * v);
    const float a = b.norm();
    if (a > 0) b += kDetailRho * a * w.at(n.row(v).transpose());
  }
}

/// A sculpted corrective (synth_rig.h, realism sculpted): brush strokes and wrinkles of its own on the drivers'
/// overlap mask; the drivers give only the mask and the local scale ‖D_v‖.
Eigen::VectorXf sculptedCorrectiveColumn(const std::vector<const float*>& shapes, const Positions& n,
                                         const MeshInfo& mi, std::mt19937& rng) {
  const int V = static_cast<int>(n.rows());
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const OverlapMask om = overlapMask(shapes, V);
  Eigen::VectorXf col = Eigen::VectorXf::Zero(3 * static_cast<Eigen::Index>(V));
  if (om.support.empty()) return col;
  std::vector<float> dNorm(static_cast<std::size_t>(V), 0.0f);
  float maxD = 0;
  for (int v : om.support) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    for (const float* s : shapes) d += Eigen::Map<const Eigen::Vector3f>(s + 3 * v);
    dNorm[v] = d.norm();
    maxD = std::max(maxD, dNorm[v]);
  }
  struct Stroke {
    Eigen::Vector3f center, dir;
    float r, alpha;
  };
  std::vector<Stroke> strokes;
  const int nStrokes = 3 + static_cast<int>(rng() % 4);
  for (int k = 0; k < nStrokes; ++k) {
    int c = om.support[rng() % om.support.size()];
    for (int tries = 0; tries < 20 && om.mask[c] < 0.5f; ++tries) c = om.support[rng() % om.support.size()];
    const Eigen::Vector3f N = mi.normal0.row(c).transpose();
    Eigen::Vector3f t = randomUnit(rng);
    t -= t.dot(N) * N;
    t = t.norm() > 1e-3f ? Eigen::Vector3f(t.normalized()) : Eigen::Vector3f::Zero();
    const float theta = 1.2f * u01(rng);  // mostly inflate / deflate, partly drag along the skin
    const float r = (2.0f + 4.0f * u01(rng)) * mi.meanEdge;
    const float alpha = (0.05f + 0.10f * u01(rng)) * maxD * ((rng() & 1u) ? 1.0f : -1.0f);
    strokes.push_back({n.row(c).transpose(), std::sin(theta) * t, r, alpha});
    strokes.back().dir += std::cos(theta) * N;  // the normal part uses each vertex's own normal below
  }
  const Waves w = randomWaves(rng, kWrinkleLambdaMin * mi.meanEdge, kWrinkleLambdaMax * mi.meanEdge);
  for (int v : om.support) {
    const Eigen::Vector3f x = n.row(v).transpose(), N = mi.normal0.row(v).transpose();
    Eigen::Vector3f c = kWrinkleRho * dNorm[v] * w.at(x);
    for (const Stroke& s : strokes) {
      const float d2 = (x - s.center).squaredNorm();
      if (d2 >= 9.0f * s.r * s.r) continue;
      const Eigen::Vector3f tangentPart = s.dir - s.dir.dot(N) * N;  // the stroke's drag, on this vertex's plane
      const float normalPart = std::sqrt(std::max(0.0f, 1.0f - tangentPart.squaredNorm()));
      c += s.alpha * std::exp(-d2 / (s.r * s.r)) * (normalPart * N + tangentPart);
    }
    col.segment<3>(3 * static_cast<Eigen::Index>(v)) = om.mask[v] * c;
  }
  return col;
}

Eigen::VectorXf correctiveColumn(const std::vector<const float*>& shapes, const Positions& n, const Triangles& T,
                                 const MeshInfo& mi, std::mt19937& rng) {
  const int V = static_cast<int>(n.rows());
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const int m = static_cast<int>(shapes.size());
  Eigen::VectorXf col = Eigen::VectorXf::Zero(3 * V);
  const OverlapMask om = overlapMask(shapes, V);
  if (om.support.empty()) return col;
  const std::vector<int>& support = om.support;
  const std::vector<float>& mask = om.mask;
  // combined shape P = n + D
  Positions P = n;
  float maxD = 0;
  for (int v = 0; v < V; ++v) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    for (int i = 0; i < m; ++i) d += Eigen::Map<const Eigen::Vector3f>(shapes[i] + 3 * v);
    P.row(v) += d.transpose();
    if (mask[v] > 0) maxD = std::max(maxD, d.norm());
  }
  // length preservation: Jacobi passes on the support
  Positions Q = P;
  std::vector<Eigen::Vector3f> step(support.size());
  for (int pass = 0; pass < 4; ++pass) {
    for (std::size_t s = 0; s < support.size(); ++s) {
      const int v = support[s];
      Eigen::Vector3f acc = Eigen::Vector3f::Zero();
      int cnt = 0;
      for (int e = mi.vertEdges.offsets[v]; e < mi.vertEdges.offsets[v + 1]; ++e) {
        const Eigen::Vector3f cur = Q.row(v) - Q.row(mi.vertEdges.items[e]);
        const float L = cur.norm();
        if (L > 0) acc += 0.5f * (mi.restLen[e] - L) / L * cur;
        ++cnt;
      }
      step[s] = cnt ? Eigen::Vector3f(acc / static_cast<float>(cnt)) : Eigen::Vector3f::Zero();
    }
    for (std::size_t s = 0; s < support.size(); ++s) Q.row(support[s]) += step[s].transpose();
  }
  // bumps
  const int nBumps = 2 + static_cast<int>(rng() % 3);
  std::vector<std::tuple<Eigen::Vector3f, float, float>> bumps;
  for (int b = 0; b < nBumps && !support.empty(); ++b) {
    int c = support[rng() % support.size()];
    for (int tries = 0; tries < 20 && mask[c] < 0.5f; ++tries) c = support[rng() % support.size()];
    const float r = (3.0f + 5.0f * u01(rng)) * mi.meanEdge;
    const float alpha = (0.03f + 0.07f * u01(rng)) * maxD * ((rng() & 1u) ? 1.0f : -1.0f);
    bumps.emplace_back(n.row(c).transpose(), r, alpha);
  }
  for (int v : support) {
    // area ratio and deformed normal
    float area = 0;
    Eigen::Vector3f nrm = Eigen::Vector3f::Zero();
    for (int k = mi.vertTris.offsets[v]; k < mi.vertTris.offsets[v + 1]; ++k) {
      const Eigen::Vector3f nt = triNormal(P, T, mi.vertTris.items[k]);
      area += 0.5f * nt.norm() / 3.0f;
      nrm += nt;
    }
    nrm = nrm.norm() > 0 ? Eigen::Vector3f(nrm.normalized()) : Eigen::Vector3f(mi.normal0.row(v).transpose());
    const float ratio = mi.vertArea0[v] > 0 ? std::clamp(area / mi.vertArea0[v], 0.0f, 2.0f) : 1.0f;
    const Eigen::Vector3f D = (P.row(v) - n.row(v)).transpose();
    Eigen::Vector3f c = (Q.row(v) - P.row(v)).transpose() + 0.5f * (1.0f - ratio) * D.norm() * nrm;
    for (const auto& [center, r, alpha] : bumps) {
      const float d2 = (n.row(v).transpose() - center).squaredNorm();
      if (d2 < 9.0f * r * r) c += alpha * std::exp(-d2 / (r * r)) * mi.normal0.row(v).transpose();
    }
    col.segment<3>(3 * static_cast<Eigen::Index>(v)) = mask[v] * c;
  }
  return col;
}

/// A clip that exercises every control: each control gets 1–3 smooth activations over 10 s (keys every 0.1 s).
Clip exerciseClip(const std::vector<std::string>& controls, unsigned seed) {
  Clip clip;
  clip.name = "synth_exercise";
  clip.channels = controls;
  clip.interpolation = Interpolation::Linear;
  const int K = 101;
  for (int k = 0; k < K; ++k) clip.times.push_back(0.1 * k);
  clip.values = Eigen::MatrixXf::Zero(K, static_cast<Eigen::Index>(controls.size()));
  std::mt19937 rng(seed ^ 0x5eedu);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (std::size_t c = 0; c < controls.size(); ++c) {
    const int bumps = 1 + static_cast<int>(rng() % 3);
    for (int b = 0; b < bumps; ++b) {
      const float t0 = 10.0f * u01(rng), width = 0.5f + 1.5f * u01(rng), peak = 0.4f + 0.6f * u01(rng);
      for (int k = 0; k < K; ++k) {
        const float x = (static_cast<float>(clip.times[k]) - t0) / width;
        if (std::fabs(x) < 1.0f)
          clip.values(k, static_cast<Eigen::Index>(c)) = std::max(clip.values(k, static_cast<Eigen::Index>(c)),
                                                                  peak * 0.5f * (1.0f + std::cos(3.14159265f * x)));
      }
    }
  }
  return clip;
}

}  // namespace

// ---- [SECTION] assembly ------------------------------------------------------------------------------------------

Rig makeSynthRig(const Rig& base, const SynthOptions& options, const Progress& progress, SynthStats* stats) {
  if (options.minVertices < 0 || options.minVertices > 4000000)
    throw InvalidInput("makeSynthRig: minVertices: expected 0..4000000, got " + std::to_string(options.minVertices));
  if (options.correctives < 0)
    throw InvalidInput("makeSynthRig: correctives: expected >= 0, got " + std::to_string(options.correctives));
  std::vector<int> prim;  // base target indices of primaries
  for (int j = 0; j < base.nTargets(); ++j)
    if (j < base.rules.nTargets() && base.rules.targets[j].kind == TargetKind::Primary) prim.push_back(j);
  if (prim.empty()) throw InvalidInput("makeSynthRig: base rig \"" + base.name + "\": expected primary targets, got none");
  if (base.nTriangles() == 0) throw InvalidInput("makeSynthRig: base rig \"" + base.name + "\": expected triangles, got none");
  const int P0 = static_cast<int>(prim.size());
  const int V0 = base.nVertices();

  // 1. subdivision of the face region
  report(progress, "synth: subdivide", 0.0);
  Eigen::MatrixXf Bp0(3 * static_cast<Eigen::Index>(V0), P0);
  for (int i = 0; i < P0; ++i) Bp0.col(i) = base.B.col(prim[i]);
  std::vector<char> face(V0, 0);
  for (int v = 0; v < V0; ++v)
    for (int i = 0; i < P0 && !face[v]; ++i) face[v] = Bp0.block<3, 1>(3 * v, i).norm() > 1e-4f;
  const Subdivision sub = subdivideLongestEdges(base.n, base.triangles, face, options.minVertices);
  Eigen::MatrixXf Bp = interpolateRows(Bp0, 3, sub);
  const Positions& n = sub.n;
  const Triangles& T = sub.triangles;
  const int V = static_cast<int>(n.rows());
  const MeshInfo mi = meshInfo(n, T);
  const bool sculpted = options.realism == SynthRealism::Sculpted;
  if (sculpted) {  // every primary's own fine detail, at every vertex (no interpolated rows remain)
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < P0; ++i) {
      std::mt19937 rng(options.seed * 2654435761u + static_cast<unsigned>(i) * 40503u + 17u);
      addSculptedDetail(Bp.col(i).data(), n, mi.meanEdge, rng);
    }
  }
  report(progress, "synth: subdivide", 1.0);

  // 2.–3. in-betweens
  report(progress, "synth: in-betweens", 0.0);
  std::vector<InBetween> ibs;
  std::vector<std::vector<int>> ibOf(P0);  // in-between indices per primary
  for (int i = 0; i < P0; ++i) {
    bool eyelid = false;
    const std::vector<float> keys = inBetweenKeys(base.targetNames[prim[i]], eyelid);
    for (float w0 : keys) {
      std::mt19937 rng(options.seed * 7919u + static_cast<unsigned>(i) * 131u + static_cast<unsigned>(w0 * 1000));
      ibOf[i].push_back(static_cast<int>(ibs.size()));
      ibs.push_back(makeInBetween(Bp, i, w0, eyelid, n, mi, rng));
      if (sculpted) addSculptedDetail(ibs.back().column.data(), n, mi.meanEdge, rng);  // sculpted key: own detail
    }
    report(progress, "synth: in-betweens", (i + 1.0) / P0);
  }

  // 4. driver sets
  Eigen::MatrixXf A(V, P0);  // block norms of primaries
  for (int i = 0; i < P0; ++i)
    for (int v = 0; v < V; ++v) A(v, i) = Bp.block<3, 1>(3 * v, i).norm();
  const Eigen::VectorXf colSum = A.colwise().sum().transpose();
  Eigen::MatrixXf overlap = Eigen::MatrixXf::Zero(P0, P0);
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < P0; ++i)
    for (int j = i + 1; j < P0; ++j) {
      const float den = std::min(colSum[i], colSum[j]);
      const float o = den > 0 ? A.col(i).cwiseMin(A.col(j)).sum() / den : 0.0f;
      overlap(i, j) = overlap(j, i) = o;
    }
  auto name = [&](int i) -> const std::string& { return base.targetNames[prim[i]]; };
  std::vector<std::tuple<float, int, int>> pairs;
  for (int i = 0; i < P0; ++i)
    for (int j = i + 1; j < P0; ++j)
      if (overlap(i, j) > 0.02f && !antagonists(name(i), name(j))) pairs.emplace_back(-overlap(i, j), i, j);
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::vector<Driver>> sets;
  std::set<std::vector<int>> seen;
  auto key = [](const std::vector<Driver>& s) {
    std::vector<int> k;
    for (const auto& d : s) k.push_back(d.primary * 16 + d.ib + 1);
    std::sort(k.begin(), k.end());
    return k;
  };
  const int nTarget = options.correctives;
  const int nTriple = static_cast<int>(std::lround(0.25 * nTarget)), nIb = static_cast<int>(std::lround(0.10 * nTarget));
  std::vector<std::vector<Driver>> triples, ibSets, pairSets;
  for (const auto& [o, i, j] : pairs) {
    pairSets.push_back({{i, -1}, {j, -1}});
    // the best third driver for this pair
    int best = -1;
    float bestScore = 0.02f;
    for (int k = 0; k < P0; ++k) {
      if (k == i || k == j || antagonists(name(i), name(k)) || antagonists(name(j), name(k))) continue;
      const float sc = std::min(overlap(i, k), overlap(j, k));
      if (sc > bestScore) bestScore = sc, best = k;
    }
    if (best >= 0) triples.push_back({{i, -1}, {j, -1}, {best, -1}});
    for (int side = 0; side < 2; ++side) {
      const int p = side ? j : i, other = side ? i : j;
      if (!ibOf[p].empty()) ibSets.push_back({{p, static_cast<int>(ibOf[p].size() / 2)}, {other, -1}});
    }
  }
  auto take = [&](std::vector<std::vector<Driver>>& from, int count) {
    int got = 0;
    for (auto& s : from) {
      if (got >= count || static_cast<int>(sets.size()) >= nTarget) break;
      if (seen.insert(key(s)).second) sets.push_back(s), ++got;
    }
    return got;
  };
  take(triples, nTriple);
  take(ibSets, nIb);
  take(pairSets, nTarget - static_cast<int>(sets.size()));
  take(triples, nTarget - static_cast<int>(sets.size()));
  take(ibSets, nTarget - static_cast<int>(sets.size()));
  if (static_cast<int>(sets.size()) < nTarget) {  // large requests (2,000 targets): every further third driver,
    std::vector<std::tuple<float, int, int, int>> more;  // best overlap first, then every in-between key
    for (const auto& [o, i, j] : pairs)
      for (int k = 0; k < P0; ++k) {
        if (k == i || k == j || antagonists(name(i), name(k)) || antagonists(name(j), name(k))) continue;
        const float sc = std::min(overlap(i, k), overlap(j, k));
        if (sc > 0.02f) more.emplace_back(-sc, i, j, k);
      }
    std::sort(more.begin(), more.end());
    std::vector<std::vector<Driver>> extra;
    for (const auto& [sc, i, j, k] : more) extra.push_back({{i, -1}, {j, -1}, {k, -1}});
    take(extra, nTarget - static_cast<int>(sets.size()));
    extra.clear();
    for (const auto& [o, i, j] : pairs)
      for (int side = 0; side < 2; ++side) {
        const int p = side ? j : i, other = side ? i : j;
        for (int k = 0; k < static_cast<int>(ibOf[p].size()); ++k) extra.push_back({{p, k}, {other, -1}});
      }
    take(extra, nTarget - static_cast<int>(sets.size()));
  }
  const int NC = static_cast<int>(sets.size());

  // 5. corrective content, in parallel
  report(progress, "synth: correctives", 0.0);
  const int NI = static_cast<int>(ibs.size());
  const Eigen::Index rows = 3 * static_cast<Eigen::Index>(V);
  Rig rig;
  rig.B.resize(rows, P0 + NI + NC);
  rig.B.leftCols(P0) = Bp;
  // in-between shapes at their key: w0 b + column (drivers use the full sculpted shape)
  std::vector<Eigen::VectorXf> ibShape(NI);
  for (int k = 0; k < NI; ++k) {
    rig.B.col(P0 + k) = ibs[k].column;
    ibShape[k] = ibs[k].w0 * Bp.col(ibs[k].primary) + ibs[k].column;
  }
  std::atomic<int> done{0};
#pragma omp parallel for schedule(dynamic)
  for (int c = 0; c < NC; ++c) {
    std::vector<const float*> shapes;
    for (const auto& d : sets[c])
      shapes.push_back(d.ib < 0 ? Bp.col(d.primary).data() : ibShape[ibOf[d.primary][d.ib]].data());
    std::mt19937 rng(options.seed * 1000003u + static_cast<unsigned>(c) * 7907u);
    rig.B.col(P0 + NI + c) = sculpted ? sculptedCorrectiveColumn(shapes, n, mi, rng) : correctiveColumn(shapes, n, T, mi, rng);
    const int k = ++done;
    if (omp_get_thread_num() == 0) report(progress, "synth: correctives", static_cast<double>(k) / NC);
  }
  report(progress, "synth: correctives", 1.0);

  // 6. names, rules, jaw, uv, clips
  rig.name = "synth-" + base.name + "-" + std::to_string(V) + "v-" + std::to_string(P0 + NI + NC) + "t-seed" +
             std::to_string(options.seed) + (sculpted ? "-sculpted" : "");
  rig.synthetic = true;
  rig.n = n;
  rig.triangles = T;
  if (base.uv.rows() == V0) {
    const Eigen::MatrixXf uv0 = base.uv;
    const Eigen::MatrixXf uv = interpolateRows(Eigen::Map<const Eigen::MatrixXf>(uv0.data(), V0, 2), 1, sub);
    rig.uv = uv;
  }
  rig.rules.controls = base.rules.controls;
  for (int i = 0; i < P0; ++i) {
    rig.targetNames.push_back(name(i));
    rig.rules.targets.push_back(base.rules.targets[prim[i]]);
  }
  for (int k = 0; k < NI; ++k) {
    const int c = ibs[k].primary;
    rig.targetNames.push_back(name(c) + "_ib" + std::to_string(static_cast<int>(std::lround(ibs[k].w0 * 100))));
    TargetRule r;
    r.kind = TargetKind::InBetween;
    r.control = base.rules.targets[prim[c]].control;
    r.w0 = ibs[k].w0;
    rig.rules.targets.push_back(r);
  }
  int two = 0, three = 0, ibDriven = 0;
  for (int c = 0; c < NC; ++c) {
    std::string nm = "corr_";
    TargetRule r;
    r.kind = TargetKind::Corrective;
    bool usesIb = false;
    for (std::size_t d = 0; d < sets[c].size(); ++d) {
      const Driver& dr = sets[c][d];
      const int target = dr.ib < 0 ? dr.primary : P0 + ibOf[dr.primary][dr.ib];
      r.drivers.push_back(target);
      nm += (d ? "+" : "") + rig.targetNames[target];
      usesIb |= dr.ib >= 0;
    }
    (sets[c].size() == 2 ? two : three)++;
    ibDriven += usesIb;
    rig.targetNames.push_back(nm);
    rig.rules.targets.push_back(r);
  }
  rig.jaw = base.jaw;
  if (base.jaw.present && base.jaw.skinWeights.size() == V0) {
    const Eigen::MatrixXf s0 = base.jaw.skinWeights;
    rig.jaw.skinWeights = interpolateRows(s0, 1, sub).col(0);
  }
  rig.clips = base.clips;
  rig.clips.push_back(exerciseClip(rig.rules.controls, options.seed));
  rig.validate(rig.name);
  if (stats) {
    stats->baseVertices = V0;
    stats->vertices = V;
    stats->triangles = static_cast<int>(T.rows());
    stats->primaries = P0;
    stats->inBetweens = NI;
    stats->correctives = NC;
    stats->twoWay = two;
    stats->threeWay = three;
    stats->inBetweenDriven = ibDriven;
  }
  return rig;
}

}  // namespace fplay::core
