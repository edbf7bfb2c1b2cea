// mesh_bvh.cpp — triangle BVH build / refit / raycast and the brute-force reference (mesh_bvh.h).
#include "core/mesh_bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/finite.h"

namespace fplay::core {

namespace {
constexpr int kLeafTriangles = 4;

/// Möller–Trumbore; both faces. Returns t (or nothing) and barycentrics u, v.
bool intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
               const Eigen::Vector3f& c, float tMax, float& t, float& u, float& v) {
  const Eigen::Vector3f e1 = b - a, e2 = c - a;
  const Eigen::Vector3f p = d.cross(e2);
  const float det = e1.dot(p);
  if (det == 0.0f || !std::isfinite(det)) return false;
  const float inv = 1.0f / det;
  const Eigen::Vector3f s = o - a;
  u = s.dot(p) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  const Eigen::Vector3f q = s.cross(e1);
  v = d.dot(q) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  t = e2.dot(q) * inv;
  return t >= 0.0f && t <= tMax;
}

/// Slab test of the ray against a box, within [0, tMax]. invD[a] = 1/d[a], 0 where d[a] == 0 (no infinities: the
/// core tests run with FP traps in Debug builds).
bool hitsBox(const Eigen::AlignedBox3f& box, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
             const Eigen::Vector3f& invD, float tMax) {
  float t0 = 0.0f, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {  // parallel to this slab: inside it or a miss
      if (o[a] < box.min()[a] || o[a] > box.max()[a]) return false;
      continue;
    }
    float ta = (box.min()[a] - o[a]) * invD[a], tb = (box.max()[a] - o[a]) * invD[a];
    if (ta > tb) std::swap(ta, tb);
    // Conservative by a few ulps (Ize 2013, "Robust BVH ray traversal"): a hit on a box face still enters it.
    tb *= 1.0f + 4.0f * std::numeric_limits<float>::epsilon();
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

void checkRay(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction) {
  if (!allFinite(origin)) throw InvalidInput("raycast: origin: expected finite coordinates");
  if (!allFinite(direction) || direction.isZero(0.0f))
    throw InvalidInput("raycast: direction: expected a finite non-zero vector");
}

RayHit makeHit(const Triangles& tris, const Positions& P, int f, float t, float u, float v, const Eigen::Vector3f& o,
               const Eigen::Vector3f& d) {
  RayHit h;
  h.triangle = f;
  h.t = t;
  h.u = u;
  h.v = v;
  h.point = o + t * d;
  float best = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3; ++k) {
    const int vi = tris(f, k);
    const float dist = (P.row(vi).transpose() - h.point).squaredNorm();
    if (dist < best) {
      best = dist;
      h.vertex = vi;
    }
  }
  return h;
}

void checkMesh(const Triangles& tris, const Positions& P) {
  const Eigen::Index V = P.rows();
  for (Eigen::Index f = 0; f < tris.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (tris(f, k) < 0 || tris(f, k) >= V)
        throw InvalidInput("MeshBvh: triangle " + std::to_string(f) + ": vertex index expected 0.." +
                           std::to_string(V - 1) + ", got " + std::to_string(tris(f, k)));
  for (Eigen::Index v = 0; v < V; ++v)
    if (!allFinite(P.row(v).data(), 3)) throw InvalidInput("MeshBvh: position " + std::to_string(v) + ": expected finite coordinates");
}
}  // namespace

MeshBvh::MeshBvh(const Triangles& tris, const Positions& positions) : tris_(tris), positions_(positions) {
  checkMesh(tris_, positions_);
  const int F = static_cast<int>(tris_.rows());
  order_.resize(static_cast<std::size_t>(F));
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Eigen::Vector3f> centroids(static_cast<std::size_t>(F));
  for (int f = 0; f < F; ++f)
    centroids[static_cast<std::size_t>(f)] =
        (positions_.row(tris_(f, 0)) + positions_.row(tris_(f, 1)) + positions_.row(tris_(f, 2))).transpose() / 3.0f;
  if (F > 0) {
    nodes_.reserve(static_cast<std::size_t>(2 * F / kLeafTriangles + 2));
    build(0, F, centroids);
  }
  refit(positions_);
}

int MeshBvh::build(int begin, int end, const std::vector<Eigen::Vector3f>& centroids) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{Eigen::AlignedBox3f(), begin, end, -1});
  if (end - begin <= kLeafTriangles) return id;
  Eigen::AlignedBox3f cb;
  for (int i = begin; i < end; ++i) cb.extend(centroids[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])]);
  int axis = 0;
  cb.sizes().maxCoeff(&axis);
  if (!(cb.sizes()[axis] > 0.0f)) return id;  // coincident centroids: one leaf
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
    return centroids[static_cast<std::size_t>(a)][axis] < centroids[static_cast<std::size_t>(b)][axis];
  });
  build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[static_cast<std::size_t>(id)].right = right;
  return id;
}

void MeshBvh::refit(const Positions& positions) {
  if (positions.rows() != positions_.rows())
    throw InvalidInput("MeshBvh::refit: positions: expected " + std::to_string(positions_.rows()) +
                       " rows (the mesh's vertices), got " + std::to_string(positions.rows()));
  if (&positions != &positions_) {
    for (Eigen::Index v = 0; v < positions.rows(); ++v)
      if (!allFinite(positions.row(v).data(), 3))
        throw InvalidInput("MeshBvh::refit: position " + std::to_string(v) + ": expected finite coordinates");
    positions_ = positions;
  }
  // Children follow their parent, so a reverse sweep sees both children before the parent.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    n.box.setEmpty();
    if (n.right < 0) {
      for (int k = n.begin; k < n.end; ++k) {
        const int f = order_[static_cast<std::size_t>(k)];
        for (int c = 0; c < 3; ++c) n.box.extend(positions_.row(tris_(f, c)).transpose());
      }
    } else {
      n.box.extend(nodes_[i + 1].box);
      n.box.extend(nodes_[static_cast<std::size_t>(n.right)].box);
    }
  }
}

std::optional<RayHit> MeshBvh::raycast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float tMax) const {
  checkRay(origin, direction);
  if (nodes_.empty()) return std::nullopt;
  Eigen::Vector3f invD;
  for (int a = 0; a < 3; ++a) invD[a] = direction[a] != 0.0f ? 1.0f / direction[a] : 0.0f;
  float best = tMax, bu = 0, bv = 0;
  int bestF = -1;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int id = stack[--top];
    const Node& n = nodes_[static_cast<std::size_t>(id)];
    if (!hitsBox(n.box, origin, direction, invD, best)) continue;
    if (n.right < 0) {
      for (int k = n.begin; k < n.end; ++k) {
        const int f = order_[static_cast<std::size_t>(k)];
        float t, u, v;
        if (intersect(origin, direction, positions_.row(tris_(f, 0)).transpose(), positions_.row(tris_(f, 1)).transpose(),
                      positions_.row(tris_(f, 2)).transpose(), best, t, u, v) &&
            (t < best || bestF < 0 || (t == best && f < bestF))) {
          best = t;
          bu = u;
          bv = v;
          bestF = f;
        }
      }
    } else {
      FPLAY_ASSERT(top + 2 <= 128, "BVH deeper than the traversal stack");
      stack[top++] = n.right;
      stack[top++] = id + 1;
    }
  }
  if (bestF < 0) return std::nullopt;
  return makeHit(tris_, positions_, bestF, best, bu, bv, origin, direction);
}

std::optional<RayHit> MeshBvh::raycastBruteForce(const Triangles& tris, const Positions& positions,
                                                 const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                                                 float tMax) {
  checkRay(origin, direction);
  checkMesh(tris, positions);
  float best = tMax, bu = 0, bv = 0;
  int bestF = -1;
  for (Eigen::Index f = 0; f < tris.rows(); ++f) {
    float t, u, v;
    if (intersect(origin, direction, positions.row(tris(f, 0)).transpose(), positions.row(tris(f, 1)).transpose(),
                  positions.row(tris(f, 2)).transpose(), best, t, u, v) &&
        (t < best || bestF < 0)) {
      best = t;
      bu = u;
      bv = v;
      bestF = static_cast<int>(f);
    }
  }
  if (bestF < 0) return std::nullopt;
  return makeHit(tris, positions, bestF, best, bu, bv, origin, direction);
}

}  // namespace fplay::core
