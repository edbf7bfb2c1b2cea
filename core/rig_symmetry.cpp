// rig_symmetry.cpp — symmetry plane, mirror vertices and mirror controls of a rig (rig_symmetry.h).
#include "core/rig_symmetry.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.h"
#include "core/kd_tree.h"

namespace fplay::core {

void RigSymmetryOptions::validate() const {
  if (!std::isfinite(tolerance))
    throw InvalidInput("RigSymmetryOptions: tolerance: expected a finite value (< 0 = automatic), got non-finite");
  if (samples < 3) throw InvalidInput("RigSymmetryOptions: samples: expected >= 3, got " + std::to_string(samples));
  if (iterations < 0)
    throw InvalidInput("RigSymmetryOptions: iterations: expected >= 0, got " + std::to_string(iterations));
}

std::string mirrorName(const std::string& name) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_left", "_right"}, {"Left", "Right"}, {"left", "right"}, {"_L", "_R"}, {"_l", "_r"}, {".L", ".R"}, {".l", ".r"}};
  static const std::pair<const char*, const char*> kPrefixes[] = {
      {"Left_", "Right_"}, {"left_", "right_"}, {"L_", "R_"}, {"l_", "r_"}};
  auto endsWith = [&](const std::string& s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  auto startsWith = [&](const std::string& s) { return name.size() > s.size() && name.compare(0, s.size(), s) == 0; };
  for (const auto& [a, b] : kSuffixes)
    for (int side = 0; side < 2; ++side) {
      const std::string from = side ? b : a, to = side ? a : b;
      if (endsWith(from)) return name.substr(0, name.size() - from.size()) + to;
    }
  for (const auto& [a, b] : kPrefixes)
    for (int side = 0; side < 2; ++side) {
      const std::string from = side ? b : a, to = side ? a : b;
      if (startsWith(from)) return to + name.substr(from.size());
    }
  return "";
}

std::vector<int> mirrorControls(const std::vector<std::string>& names) {
  std::unordered_map<std::string, int> index;
  for (std::size_t c = 0; c < names.size(); ++c) index.emplace(names[c], static_cast<int>(c));
  std::vector<int> mirror(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto it = index.find(mirrorName(names[c]));
    mirror[c] = it != index.end() ? it->second : static_cast<int>(c);
  }
  // Pairs must be mutual (a name table with both "a_L" ↔ "a_R" and a stray match could otherwise be one-sided).
  for (std::size_t c = 0; c < names.size(); ++c)
    if (mirror[static_cast<std::size_t>(mirror[c])] != static_cast<int>(c)) mirror[c] = static_cast<int>(c);
  return mirror;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  return v[m];
}

/// Distances from R(p) to the nearest point, over the samples.
std::vector<double> mirrorDistances(const SymmetryPlane& plane, const Positions& n, const std::vector<int>& samples,
                                    const KdTree& tree) {
  std::vector<double> d(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    d[i] = tree.nearest(plane.reflect(n.row(samples[i]).transpose().cast<double>())).distance;
  return d;
}

}  // namespace

SymmetryPlane findSymmetryPlane(const Positions& n, const RigSymmetryOptions& options) {
  options.validate();
  const Eigen::Index V = n.rows();
  if (V < 3) throw InvalidInput("findSymmetryPlane: points: expected >= 3 rows, got " + std::to_string(V));
  const KdTree tree(n);  // checks finiteness
  std::vector<int> samples;
  const Eigen::Index step = std::max<Eigen::Index>(1, V / options.samples);
  for (Eigen::Index v = 0; v < V; v += step) samples.push_back(static_cast<int>(v));

  const Eigen::MatrixX3d P = n.cast<double>();
  const Eigen::Vector3d centroid = P.colwise().mean().transpose();
  const Eigen::MatrixX3d C = P.rowwise() - centroid.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C.transpose() * C);
  std::vector<Eigen::Vector3d> normals;
  for (int a = 0; a < 3; ++a) normals.push_back(eig.eigenvectors().col(a).normalized());
  for (int a = 0; a < 3; ++a) normals.push_back(Eigen::Vector3d::Unit(a));

  SymmetryPlane best;
  double bestScore = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& nn : normals) {
    SymmetryPlane p;
    p.normal = nn;
    p.offset = nn.dot(centroid);
    const double score = median(mirrorDistances(p, n, samples, tree));
    if (score < bestScore) {
      bestScore = score;
      best = p;
    }
  }
  // Refinement on mirror pairs.
  for (int it = 0; it < options.iterations; ++it) {
    std::vector<double> dist(samples.size());
    std::vector<int> partner(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const KdTree::Hit h = tree.nearest(best.reflect(P.row(samples[i]).transpose()));
      dist[i] = h.distance;
      partner[i] = h.index;
    }
    const double cut = 3.0 * median(dist);
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (dist[i] > cut) continue;
      const Eigen::Vector3d d = P.row(samples[i]).transpose() - P.row(partner[i]).transpose();
      dir += best.normal.dot(d) >= 0 ? d : -d;
    }
    if (dir.norm() == 0.0) break;  // every sample lies on the plane
    SymmetryPlane next;
    next.normal = dir.normalized();
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (dist[i] > cut) continue;
      sum += next.normal.dot(0.5 * (P.row(samples[i]) + P.row(partner[i])).transpose());
      ++count;
    }
    next.offset = sum / count;
    const bool converged = (next.normal - best.normal).norm() < 1e-12 && std::abs(next.offset - best.offset) < 1e-12;
    best = next;
    if (converged) break;
  }
  // A canonical sign: the normal's largest component positive.
  Eigen::Index a = 0;
  best.normal.cwiseAbs().maxCoeff(&a);
  if (best.normal[a] < 0) {
    best.normal = -best.normal;
    best.offset = -best.offset;
  }
  return best;
}

RigSymmetry rigSymmetry(const Rig& rig, const RigSymmetryOptions& options) {
  options.validate();
  RigSymmetry s;
  s.plane = findSymmetryPlane(rig.n, options);
  s.mirrorControl = mirrorControls(rig.rules.controls);
  s.tolerance = options.tolerance;
  if (s.tolerance < 0) {
    std::vector<double> edges;
    edges.reserve(static_cast<std::size_t>(rig.nTriangles()) * 3);
    for (Eigen::Index f = 0; f < rig.triangles.rows(); ++f)
      for (int e = 0; e < 3; ++e)
        edges.push_back((rig.n.row(rig.triangles(f, e)) - rig.n.row(rig.triangles(f, (e + 1) % 3))).cast<double>().norm());
    s.tolerance = edges.empty() ? 1e-3 * (rig.n.colwise().maxCoeff() - rig.n.colwise().minCoeff()).cast<double>().norm()
                                : median(edges);
  }
  const KdTree tree(rig.n);
  const int V = rig.nVertices();
  s.mirrorVertex.assign(static_cast<std::size_t>(V), -1);
  double sum2 = 0.0;
  for (int v = 0; v < V; ++v) {
    const KdTree::Hit h = tree.nearest(s.plane.reflect(rig.n.row(v).transpose().cast<double>()));
    if (h.distance > s.tolerance) continue;
    s.mirrorVertex[static_cast<std::size_t>(v)] = h.index;
    sum2 += h.distance * h.distance;
    ++s.matched;
  }
  s.rmsError = s.matched > 0 ? std::sqrt(sum2 / s.matched) : 0.0;
  return s;
}

}  // namespace fplay::core
