// box_qp.cpp — the box-constrained convex QP of box_qp.h by a primal active-set method.
#include "core/box_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

Eigen::VectorXd boxQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi) {
  const Eigen::Index n = g.size();
  if (H.rows() != n || H.cols() != n || lo.size() != n || hi.size() != n)
    throw InvalidInput("boxQp: expected H " + std::to_string(n) + " x " + std::to_string(n) + " and bounds of " +
                       std::to_string(n) + ", got H " + std::to_string(H.rows()) + " x " + std::to_string(H.cols()) +
                       ", lo " + std::to_string(lo.size()) + ", hi " + std::to_string(hi.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lo[i] <= 0.0 && 0.0 <= hi[i]))
      throw InvalidInput("boxQp: bounds of " + std::to_string(i) + ": expected lo <= 0 <= hi, got [" + describe(lo[i]) +
                         ", " + describe(hi[i]) + "]");
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  // 0 free, -1 at lo, +1 at hi; a variable with lo == hi is held for good (2)
  std::vector<int> state(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(hi[i] > lo[i])) state[static_cast<std::size_t>(i)] = 2;
  for (int iter = 0; iter < 4 * n + 10; ++iter) {
    std::vector<Eigen::Index> F;
    for (Eigen::Index i = 0; i < n; ++i)
      if (state[static_cast<std::size_t>(i)] == 0) F.push_back(i);
    // Newton point on the free set with the active ones held.
    Eigen::VectorXd target = d;
    if (!F.empty()) {
      const Eigen::Index m = static_cast<Eigen::Index>(F.size());
      Eigen::MatrixXd HF(m, m);
      Eigen::VectorXd rhs(m);
      const Eigen::VectorXd grad = H * d + g;
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs[a] = -grad[F[a]];
        for (Eigen::Index b = 0; b < m; ++b) HF(a, b) = H(F[a], F[b]);
      }
      const Eigen::VectorXd step = HF.ldlt().solve(rhs);
      for (Eigen::Index a = 0; a < m; ++a) target[F[a]] += step[a];
    }
    // Move towards it, stopping at the first bound crossed.
    double s = 1.0;
    Eigen::Index blocking = -1;
    for (Eigen::Index i : F) {
      const double di = target[i] - d[i];
      if (target[i] < lo[i] && di < 0) {
        const double si = (lo[i] - d[i]) / di;
        if (si < s) s = si, blocking = i;
      } else if (target[i] > hi[i] && di > 0) {
        const double si = (hi[i] - d[i]) / di;
        if (si < s) s = si, blocking = i;
      }
    }
    d += std::max(0.0, s) * (target - d);
    if (blocking >= 0) {
      const bool atLo = target[blocking] < lo[blocking];
      d[blocking] = atLo ? lo[blocking] : hi[blocking];
      state[static_cast<std::size_t>(blocking)] = atLo ? -1 : 1;
      continue;
    }
    // At the free-set optimum: release the active bound whose multiplier has the wrong sign the most.
    const Eigen::VectorXd grad = H * d + g;
    Eigen::Index release = -1;
    double worst = 1e-14 * (1.0 + g.cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < n; ++i) {
      const int st = state[static_cast<std::size_t>(i)];
      const double v = st == -1 ? -grad[i] : st == 1 ? grad[i] : 0.0;  // > 0: moving inward lowers the objective
      if (v > worst) worst = v, release = i;
    }
    if (release < 0) break;
    state[static_cast<std::size_t>(release)] = 0;
  }
  return d.cwiseMax(lo).cwiseMin(hi);
}


}  // namespace fplay::core
