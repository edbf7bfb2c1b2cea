// manipulation.cpp — the direct-manipulation solver (formulation in manipulation.h): per drag event the jaw RBF
// (jaw handles), then BOBYQA over the free controls on ½Σγ‖o − m‖² + α‖x − x0‖² + β‖x − xd‖² + µ‖x‖².
//
// [SECTION] index: options · goalOnDragPlane · Problem (constraints, variables) · objective · Manipulator
#include "core/manipulation.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/box_qp.h"
#include "core/error.h"
#include "core/influence.h"
#include "core/jaw.h"
#include "core/stopwatch.h"
#include "core/text.h"

namespace fplay::core {

// [SECTION] options ---------------------------------------------------------------------------------------------

void ManipulationOptions::validate(int nControls) const {
  auto bad = [](const std::string& field, const std::string& range, double v) {
    throw InvalidInput("ManipulationOptions: " + field + ": expected " + range + ", got " + describe(v));
  };
  auto nonNegative = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) bad(field, "a finite value >= 0", v);
  };
  nonNegative("alpha", alpha);
  nonNegative("beta", beta);
  nonNegative("mu", mu);
  if (!(std::isfinite(pinWeight) && pinWeight > 0.0)) bad("pinWeight", "a finite value > 0", pinWeight);
  if (!std::isfinite(lengthScale)) bad("lengthScale", "a finite value (<= 0: automatic)", lengthScale);
  // isfinite first everywhere: an ordered comparison with NaN raises FE_INVALID (Debug tests trap it)
  if (!(std::isfinite(autoLengthFraction) && autoLengthFraction > 0.0 && autoLengthFraction <= 1.0))
    bad("autoLengthFraction", "a value in (0, 1]", autoLengthFraction);
  if (!(std::isfinite(influence) && influence >= 0.0 && influence <= 1.0)) bad("influence", "a value in [0, 1]", influence);
  if (!(std::isfinite(minImportance) && minImportance >= 0.0 && minImportance <= 1.0)) bad("minImportance", "a value in [0, 1]", minImportance);
  if (!(std::isfinite(jawRegion) && jawRegion > 0.0 && jawRegion <= 1.0)) bad("jawRegion", "a value in (0, 1]", jawRegion);
  if (!(std::isfinite(initialStep) && initialStep > 0.0)) bad("initialStep", "a finite value > 0", initialStep);
  if (!(std::isfinite(xTolerance) && xTolerance > 0.0)) bad("xTolerance", "a finite value > 0", xTolerance);
  if (!(std::isfinite(fTolerance) && fTolerance >= 0.0)) bad("fTolerance", "a finite value >= 0", fTolerance);
  if (maxEvaluations < 1) bad("maxEvaluations", ">= 1", maxEvaluations);
  if (predictorSteps < 0) bad("predictorSteps", ">= 0", predictorSteps);
  if (!(std::isfinite(predictorStep) && predictorStep > 0.0)) bad("predictorStep", "a finite value > 0", predictorStep);
  if (lower.size() != upper.size() || (lower.size() != 0 && lower.size() != nControls))
    throw InvalidInput("ManipulationOptions: lower/upper: expected both empty or " + std::to_string(nControls) +
                       " values each, got " + std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  for (Eigen::Index c = 0; c < lower.size(); ++c)
    if (!std::isfinite(lower[c]) || !std::isfinite(upper[c]) || lower[c] > upper[c])
      throw InvalidInput("ManipulationOptions: bounds of control " + std::to_string(c) +
                         ": expected finite lower <= upper, got [" + describe(lower[c]) + ", " + describe(upper[c]) +
                         "]");
}

// [SECTION] goalOnDragPlane -------------------------------------------------------------------------------------

Eigen::Vector3d goalOnDragPlane(const Eigen::Vector3d& rayOrigin, const Eigen::Vector3d& rayDir,
                                const Eigen::Vector3d& point, const Eigen::Vector3d& viewDir) {
  const double denom = viewDir.dot(rayDir);
  if (!std::isfinite(denom) || std::abs(denom) < 1e-12 * rayDir.norm() * viewDir.norm()) return point;
  const double s = viewDir.dot(point - rayOrigin) / denom;
  return rayOrigin + s * rayDir;
}

// [SECTION] Problem: the constrained vertices and the BOBYQA variables of one manipulation --------------------

struct Manipulator::Problem {
  // constraints: handle, [mirror], pins (rows 3c..3c+2 of the model)
  std::vector<int> vertices;
  std::vector<double> gamma;
  Eigen::VectorXd goals;        ///< 3k: handle and mirror rows are set per event
  HandleModel model;
  const BlendshapeOperator* modelOp = nullptr;
  // variables: x_i = x0_i + y_g for every control i of group g
  std::vector<std::vector<int>> groups;
  std::vector<int> freeControls;
  std::vector<double> yLo, yHi, step;
  std::vector<std::vector<double>> keys;  ///< per group: the in-between keys (a, w0, b) of its controls, in y, sorted
  HandleModel::Split split;
};

// [SECTION] objective ---------------------------------------------------------------------------------------------

namespace {

struct Objective {
  const std::vector<std::vector<int>>* groups = nullptr;
  const std::vector<int>* freeControls = nullptr;
  const HandleModel::Split* split = nullptr;
  const Eigen::VectorXd* goals = nullptr;
  const std::vector<double>* gamma = nullptr;
  const Eigen::VectorXd* x0 = nullptr;
  const Eigen::VectorXd* xd = nullptr;
  double alpha = 0, beta = 0, mu = 0;
  double dataWeight = 1;   ///< 1 / ℓ²
  Eigen::VectorXd x;       ///< full controls (fixed ones set once)
  Eigen::VectorXd offset;  ///< 3k
  std::vector<Eigen::Matrix3d> A;  ///< per constraint: p ↦ A p + b is the jaw LBS at this event
  std::vector<Eigen::Vector3d> b;
  Eigen::VectorXd w, p, rv;
  int evaluations = 0;
  bool profile = false;
  double activationMs = 0, productMs = 0;

  void setVariables(const double* y) {
    const std::size_t G = groups->size();
    for (std::size_t g = 0; g < G; ++g)
      for (int i : (*groups)[g]) x[i] = (*x0)[i] + y[g];
  }

  /// Weighted residuals r = sqrt(γ_c / ℓ²) (o_c − m_c), 3k values: the data term is ½‖r‖². Counts one evaluation.
  void residuals(const double* y, Eigen::VectorXd& r) {
    ++evaluations;
    setVariables(y);
    Stopwatch sw;
    split->varPlan.evaluate(x.data(), w.data());
    if (profile) activationMs += sw.lap();
    p.noalias() = offset;
    p.noalias() += split->varRows * w;
    r.resize(p.size());
    for (std::size_t c = 0; c < A.size(); ++c) {
      const Eigen::Index i = 3 * static_cast<Eigen::Index>(c);
      r.segment<3>(i) = std::sqrt((*gamma)[c] * dataWeight) * (A[c] * p.segment<3>(i) + b[c] - goals->segment<3>(i));
    }
    if (profile) productMs += sw.lap();
  }

  /// E(y): ½‖r‖² + α‖x − x0‖² + β‖x − xd‖² + µ‖x‖² over the free controls.
  double value(const double* y) {
    residuals(y, rv);
    double reg = 0.0;
    for (int i : *freeControls) {
      const double xi = x[i], a = xi - (*x0)[i], d = xi - (*xd)[i];
      reg += alpha * a * a + beta * d * d + mu * xi * xi;
    }
    return 0.5 * rv.squaredNorm() + reg;
  }

  /// Gauss–Newton steps from y (n values, updated), for a piecewise-smooth f: the in-between hats make f piecewise
  /// linear along a control with kinks at the hats' keys (keys[g], sorted). Each step
  ///   1. snaps a variable within `snap` of a key onto it;
  ///   2. linearizes r by forward differences (both one-sided ones for a variable at a key), the regularizers
  ///      exactly (they are quadratic);
  ///   3. restricts every variable to its current linear piece (between the neighbouring keys, within [lo, hi]);
  ///      a variable at a key takes the side its one-sided gradient descends on, or stays (a V-shaped minimum:
  ///      kinked[g] = 1);
  ///   4. solves that box-constrained QP and takes the step with backtracking (1, 1/2, …, 1/256) only if it
  ///      lowers E.
  /// Stops after `steps`, when a step fails, or when it is below stepTolerance. H is left at JᵀJ + (regularizers)
  /// of the last step (BOBYQA's preconditioner); lastStep: sqrt(dᵀHd) of the last step (its length in BOBYQA's
  /// whitened coordinates), or -1 when none was taken.
  void gaussNewton(std::vector<double>& y, const std::vector<double>& lo, const std::vector<double>& hi,
                   const std::vector<std::vector<double>>& keys, int steps, double stepTolerance, double snap,
                   Eigen::MatrixXd& H, double& lastStep, std::vector<char>& kinked) {
    lastStep = -1.0;
    const Eigen::Index n = static_cast<Eigen::Index>(y.size());
    Eigen::VectorXd r0, r1, regGrad(n), regDiag(n), dlo(n), dhi(n);
    Eigen::MatrixXd J;
    std::vector<double> trial(y.size());
    kinked.assign(y.size(), 0);
    auto column = [&](Eigen::Index g, double sign) {
      double& yg = y[static_cast<std::size_t>(g)];
      const double h = sign * 1e-7 * std::max(1.0, std::abs(yg));
      const double keep = yg;
      yg += h;
      residuals(y.data(), r1);
      yg = keep;
      return Eigen::VectorXd((r1 - r0) / h);
    };
    double e0 = value(y.data());
    for (int s = 0; s < steps; ++s) {
      // 1. snap onto keys
      std::vector<signed char> atKey(static_cast<std::size_t>(n), 0);
      bool snapped = false;
      for (Eigen::Index g = 0; g < n; ++g) {
        double& yg = y[static_cast<std::size_t>(g)];
        for (double k : keys[static_cast<std::size_t>(g)])
          if (std::abs(yg - k) <= snap && k >= lo[static_cast<std::size_t>(g)] && k <= hi[static_cast<std::size_t>(g)]) {
            snapped = snapped || yg != k;
            yg = k;
            atKey[static_cast<std::size_t>(g)] = 1;
            break;
          }
      }
      if (snapped) e0 = value(y.data());
      // 2. linearize
      residuals(y.data(), r0);
      J.resize(r0.size(), n);
      setVariables(y.data());
      for (Eigen::Index g = 0; g < n; ++g) {
        regGrad[g] = regDiag[g] = 0.0;
        for (int i : (*groups)[static_cast<std::size_t>(g)]) {
          regGrad[g] += 2.0 * (alpha * (x[i] - (*x0)[i]) + beta * (x[i] - (*xd)[i]) + mu * x[i]);
          regDiag[g] += 2.0 * (alpha + beta + mu);
        }
      }
      for (Eigen::Index g = 0; g < n; ++g) {
        const std::size_t gi = static_cast<std::size_t>(g);
        const double yg = y[gi];
        // 3. the current piece
        double below = lo[gi] - yg, above = hi[gi] - yg;
        for (double k : keys[gi]) {
          if (k < yg) below = std::max(below, k - yg);
          if (k > yg) above = std::min(above, k - yg);
        }
        J.col(g) = column(g, 1.0);
        dlo[g] = std::min(below, 0.0);  // y sits in [lo, hi] up to rounding
        dhi[g] = std::max(above, 0.0);
        if (!atKey[gi]) continue;
        const Eigen::VectorXd back = column(g, -1.0);
        const double up = J.col(g).dot(r0) + regGrad[g], down = back.dot(r0) + regGrad[g];  // one-sided slopes of E
        if (up < 0 && (down <= 0 || -up >= down)) {
          dlo[g] = 0.0;  // go up
        } else if (down > 0) {
          J.col(g) = back;  // go down
          dhi[g] = 0.0;
        } else {
          dlo[g] = dhi[g] = 0.0;  // a V-shaped minimum along g: stay
          kinked[gi] = 1;
        }
      }
      H = J.transpose() * J;
      H.diagonal() += regDiag;
      H.diagonal().array() += 1e-12 * (1.0 + H.diagonal().cwiseAbs().maxCoeff());
      // 4. the step
      const Eigen::VectorXd d = boxQp(H, J.transpose() * r0 + regGrad, dlo, dhi);
      if (d.cwiseAbs().maxCoeff() < stepTolerance) {
        lastStep = std::sqrt(std::max(0.0, d.dot(H * d)));
        break;
      }
      bool accepted = false;
      for (double sc = 1.0; sc >= 1.0 / 256 && !accepted; sc *= 0.5) {
        for (Eigen::Index g = 0; g < n; ++g) {
          const std::size_t gi = static_cast<std::size_t>(g);
          trial[gi] = std::clamp(y[gi] + sc * d[g], lo[gi], hi[gi]);
        }
        const double e = value(trial.data());
        if (e < e0) {
          y = trial;
          e0 = e;
          accepted = true;
          lastStep = sc * std::sqrt(std::max(0.0, d.dot(H * d)));
        }
      }
      if (!accepted) break;
    }
  }

};

double objectiveThunk(unsigned /*n*/, const double* y, double* grad, void* data) {
  (void)grad;  // BOBYQA is derivative-free
  return static_cast<Objective*>(data)->value(y);
}

/// BOBYQA's variables after preconditioning: y = clamp(y* + W z) on the groups free at y* (W = L⁻ᵀ, H_FF = LLᵀ),
/// the other groups held at their bounds. E(y(z)) ≈ E(y*) + ½‖z − z*‖² near the optimum: well conditioned.
struct Whitened {
  Objective* ob = nullptr;
  std::vector<Eigen::Index> free;
  Eigen::MatrixXd W;
  std::vector<double> ystar, lo, hi, y;
  void map(const double* z) {
    y = ystar;
    const Eigen::Index m = static_cast<Eigen::Index>(free.size());
    for (Eigen::Index a = 0; a < m; ++a) {
      double v = ystar[static_cast<std::size_t>(free[a])];
      for (Eigen::Index b = a; b < m; ++b) v += W(a, b) * z[b];  // W is upper triangular
      const std::size_t g = static_cast<std::size_t>(free[a]);
      y[g] = std::clamp(v, lo[g], hi[g]);
    }
  }
};

double whitenedThunk(unsigned /*n*/, const double* z, double* grad, void* data) {
  (void)grad;
  Whitened& w = *static_cast<Whitened*>(data);
  w.map(z);
  return w.ob->value(w.y.data());
}

struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

Eigen::VectorXd defaultBound(const Eigen::VectorXd& b, int C, double value) {
  return b.size() == 0 ? Eigen::VectorXd::Constant(C, value) : b;
}

void checkVertexAndPose(const char* who, int vertex, const Eigen::VectorXd& x, const Rig& rig) {
  const int V = rig.nVertices(), C = rig.nControls();
  if (vertex < 0 || vertex >= V)
    throw InvalidInput(std::string(who) + ": vertex: expected 0.." + std::to_string(V - 1) + ", got " +
                       std::to_string(vertex));
  if (x.size() != C)
    throw InvalidInput(std::string(who) + ": x: expected " + std::to_string(C) + " control values, got " +
                       std::to_string(x.size()));
  for (Eigen::Index c = 0; c < x.size(); ++c)
    if (!std::isfinite(x[c]))
      throw InvalidInput(std::string(who) + ": x[" + std::to_string(c) + "]: expected a finite value, got " +
                         describe(x[c]));
}

}  // namespace

// [SECTION] Manipulator -----------------------------------------------------------------------------------------

Manipulator::Manipulator(const Rig& rig, const BlendshapeOperator& M, const ManipulationOptions& options)
    : rig_(rig), op_(&M) {
  const int C = rig.nControls();
  options.validate(C);
  options_ = options;
  baseLower_ = defaultBound(options_.lower, C, 0.0);
  baseUpper_ = defaultBound(options_.upper, C, 1.0);
  jawControl_.assign(static_cast<std::size_t>(C), 0);
  for (int c : rig.jaw.controls())
    if (rig.jaw.present && c >= 0 && c < C) jawControl_[static_cast<std::size_t>(c)] = 1;
  setOperator(M);
  if (options_.symmetry) symmetry();
}

Manipulator::~Manipulator() = default;

const RigSymmetry& Manipulator::symmetry() {
  if (!symmetry_) symmetry_ = std::make_unique<RigSymmetry>(rigSymmetry(rig_));
  return *symmetry_;
}

void Manipulator::setOperator(const BlendshapeOperator& M) {
  if (M.nRows() != 3 * static_cast<Eigen::Index>(rig_.nVertices()) || M.nCols() != rig_.nTargets())
    throw InvalidInput("Manipulator: operator '" + M.name() + "': expected " + std::to_string(3 * rig_.nVertices()) +
                       " x " + std::to_string(rig_.nTargets()) + " (3V x T of rig '" + rig_.name + "'), got " +
                       std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
  op_ = &M;
  handleModel_ = HandleModel();  // rows of the old operator: extracted again at the next click
  spareModel_ = HandleModel();
  if (problem_) problem_->modelOp = nullptr;
  jawRbf_ = JawRbf(rig_, M, baseLower_, baseUpper_);
  if (active_) {
    clickState();
    rebuild();
  }
}

void Manipulator::setOptions(const ManipulationOptions& options) {
  const int C = rig_.nControls();
  options.validate(C);
  options_ = options;
  const Eigen::VectorXd lo = defaultBound(options_.lower, C, 0.0), hi = defaultBound(options_.upper, C, 1.0);
  if (lo != baseLower_ || hi != baseUpper_) {
    baseLower_ = lo;
    baseUpper_ = hi;
    jawRbf_ = JawRbf(rig_, *op_, baseLower_, baseUpper_);
  }
  if (active_) {
    lower_ = baseLower_.cwiseMin(x0_);
    upper_ = baseUpper_.cwiseMax(x0_);
    rebuild();
    std::lock_guard<std::mutex> lock(mailbox_);
    if (dragged_) ++postedSeq_;  // re-solve the latest goal with the new options
  }
}

void Manipulator::setInfluence(double t) {
  ManipulationOptions o = options_;
  o.influence = t;
  setOptions(o);
}

void Manipulator::click(int vertex, const Eigen::VectorXd& x) {
  checkVertexAndPose("Manipulator::click", vertex, x, rig_);
  if (active_) release();
  handle_ = vertex;
  x0_ = x;
  xd_ = x;
  x_ = x;
  lower_ = baseLower_.cwiseMin(x0_);
  upper_ = baseUpper_.cwiseMax(x0_);
  clickState();
  goal_ = clickPos_;
  active_ = true;
  dragged_ = false;
  events_ = 0;
  retireProblem();
  rebuild();
  std::lock_guard<std::mutex> lock(mailbox_);
  pendingGoal_ = clickPos_;
  solvedSeq_ = postedSeq_;
}

void Manipulator::retireProblem() {
  if (problem_ && problem_->modelOp == op_) spareModel_ = std::move(problem_->model);
  problem_.reset();
}

void Manipulator::clickState() {
  // vertexRows once per handle and operator (setOperator clears the model): a re-click at a new pose reuses them
  if (handleModel_.vertices() != std::vector<int>{handle_}) handleModel_ = HandleModel(rig_, *op_, {handle_});
  clickPos_ = handleModel_.positions(x0_);
  std::vector<char> candidates(jawControl_.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) candidates[c] = !jawControl_[c];
  importance_ = core::importance(handleModel_, 0, x0_, lower_, upper_, candidates);
}

void Manipulator::rebuild() {
  FPLAY_ASSERT(active_, "rebuild needs an active manipulation");
  const int C = rig_.nControls();
  // Mirror handle and the jaw.
  mirror_ = -1;
  if (options_.symmetry) {
    const int m = symmetry().mirrorVertex[static_cast<std::size_t>(handle_)];
    if (m >= 0 && m != handle_) mirror_ = m;
  }
  drivesJaw_ = jawRbf_.trained() && handleModel_.skinWeights()[0] >= options_.jawRegion;

  // Constraints: reuse the model (vertexRows) when the vertices and the representation are unchanged.
  auto P = std::make_unique<Problem>();
  P->vertices.push_back(handle_);
  P->gamma.push_back(1.0);
  if (mirror_ >= 0) {
    P->vertices.push_back(mirror_);
    P->gamma.push_back(1.0);
  }
  for (const Pin& pin : pins_)
    if (pin.vertex != handle_ && pin.vertex != mirror_) {
      P->vertices.push_back(pin.vertex);
      P->gamma.push_back(options_.pinWeight);
    }
  if (problem_ && problem_->vertices == P->vertices && problem_->modelOp == op_) {
    P->model = std::move(problem_->model);
  } else if (!problem_ && spareModel_.vertices() == P->vertices) {  // a re-click: the last problem's rows
    P->model = std::move(spareModel_);
    spareModel_ = HandleModel();
  } else {
    P->model = HandleModel(rig_, *op_, P->vertices);
  }
  P->modelOp = op_;
  const int k = P->model.nHandles();
  P->goals.resize(3 * k);
  P->goals.segment<3>(0) = clickPos_;
  const Eigen::VectorXd o0 = P->model.positions(x0_);
  if (mirror_ >= 0) {
    mirrorClickPos_ = o0.segment<3>(3);
    P->goals.segment<3>(3) = mirrorClickPos_;
  }
  for (int c = mirror_ >= 0 ? 2 : 1, pi = 0; c < k; ++pi) {
    const Pin& pin = pins_[static_cast<std::size_t>(pi)];
    if (pin.vertex == handle_ || pin.vertex == mirror_) continue;
    P->goals.segment<3>(3 * c) = pin.goal;
    ++c;
  }

  // Variables: S(t), with the mirror control of each when symmetry is on (one variable per pair).
  S_ = influenceSet(importance_, options_.influence, options_.minImportance);
  const double cmax = importance_.size() > 0 ? importance_.maxCoeff() : 0.0;
  ell_ = options_.lengthScale > 0 ? options_.lengthScale : (cmax > 0 ? options_.autoLengthFraction * cmax : 1.0);
  std::vector<char> inGroup(static_cast<std::size_t>(C), 0);
  const std::vector<int>* mirrorControl = mirror_ >= 0 ? &symmetry_->mirrorControl : nullptr;
  for (int i : S_) {
    if (inGroup[static_cast<std::size_t>(i)]) continue;
    std::vector<int> g{i};
    inGroup[static_cast<std::size_t>(i)] = 1;
    if (mirrorControl) {
      const int j = (*mirrorControl)[static_cast<std::size_t>(i)];
      if (j != i && !jawControl_[static_cast<std::size_t>(j)] && !inGroup[static_cast<std::size_t>(j)]) {
        g.push_back(j);
        inGroup[static_cast<std::size_t>(j)] = 1;
      }
    }
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int c : g) {
      lo = std::max(lo, lower_[c] - x0_[c]);
      hi = std::min(hi, upper_[c] - x0_[c]);
    }
    if (!(hi - lo > 1e-12)) {  // no room to move: the group stays fixed
      for (int c : g) inGroup[static_cast<std::size_t>(c)] = 0;
      continue;
    }
    P->groups.push_back(g);
    P->yLo.push_back(lo);
    P->yHi.push_back(hi);
    P->step.push_back(std::min(options_.initialStep, 0.5 * (hi - lo)));
    for (int c : g) P->freeControls.push_back(c);
  }
  P->split = P->model.split(inGroup);
  // Kinks of f along each variable: the keys of the hats (in-betweens, also as corrective drivers) it drives.
  std::vector<int> groupOf(static_cast<std::size_t>(C), -1);
  for (std::size_t g = 0; g < P->groups.size(); ++g)
    for (int c : P->groups[g]) groupOf[static_cast<std::size_t>(c)] = static_cast<int>(g);
  P->keys.assign(P->groups.size(), {});
  const ActivationPlan& vp = P->split.varPlan;
  for (int t = 0; t < vp.nTargets(); ++t)
    for (const ActivationPlan::Factor* f = vp.factorsBegin(t); f != vp.factorsEnd(t); ++f) {
      const int g = groupOf[static_cast<std::size_t>(f->control)];
      if (!f->hat || g < 0) continue;
      for (double k : {f->a, f->w0, f->b}) P->keys[static_cast<std::size_t>(g)].push_back(k - x0_[f->control]);
    }
  for (std::vector<double>& k : P->keys) {
    std::sort(k.begin(), k.end());
    k.erase(std::unique(k.begin(), k.end()), k.end());
  }
  problem_ = std::move(P);
}

void Manipulator::postGoal(const Eigen::Vector3d& m) {
  if (!std::isfinite(m.x()) || !std::isfinite(m.y()) || !std::isfinite(m.z()))
    throw InvalidInput("Manipulator::postGoal: m: expected finite coordinates");
  std::lock_guard<std::mutex> lock(mailbox_);
  pendingGoal_ = m;
  ++postedSeq_;
}

std::optional<SolveResult> Manipulator::solvePending() {
  Eigen::Vector3d m;
  long long seq;
  {
    std::lock_guard<std::mutex> lock(mailbox_);
    if (!active_ || postedSeq_ == solvedSeq_) return std::nullopt;
    m = pendingGoal_;
    seq = postedSeq_;
  }
  SolveResult r = solve(m);
  std::lock_guard<std::mutex> lock(mailbox_);
  solvedSeq_ = std::max(solvedSeq_, seq);
  return r;
}

SolveResult Manipulator::drag(const Eigen::Vector3d& m) {
  if (!active_) throw InvalidInput("Manipulator::drag: no active manipulation (call click first)");
  postGoal(m);
  std::optional<SolveResult> r = solvePending();
  FPLAY_ASSERT(r.has_value(), "a posted goal is solved");
  return std::move(*r);
}

SolveResult Manipulator::solve(const Eigen::Vector3d& m) {
  Stopwatch total;
  Problem& P = *problem_;
  SolveStats st;
  st.constraints = P.model.nHandles();
  st.variables = static_cast<int>(P.groups.size());
  st.varTargets = P.split.varPlan.nTargets();

  Objective ob;
  ob.x = xd_;
  // The jaw first (paper 4.1): the drag, transferred to the trained vertex, through the RBF.
  if (drivesJaw_) {
    st.jaw = true;
    const Eigen::Vector3d delta = m - clickPos_;
    const Eigen::Vector3d p0 = jawParameters(rig_.jaw, x0_.cast<float>()).cast<double>();
    Eigen::Vector3d p = jawRbf_.solve(p0, delta);
    if (mirror_ >= 0) p = 0.5 * (p + jawRbf_.solve(p0, symmetry_->plane.linear() * delta));
    jawRbf_.controlsOf(p, ob.x);
  }
  P.goals.segment<3>(0) = m;
  if (mirror_ >= 0) P.goals.segment<3>(3) = mirrorClickPos_ + symmetry_->plane.linear() * (m - clickPos_);
  const Eigen::Affine3d T = jawAffine(rig_.jaw, ob.x);
  const Eigen::VectorXd& s = P.model.skinWeights();
  const int k = P.model.nHandles();
  ob.A.resize(static_cast<std::size_t>(k));
  ob.b.resize(static_cast<std::size_t>(k));
  for (int c = 0; c < k; ++c) {
    ob.A[static_cast<std::size_t>(c)] = Eigen::Matrix3d::Identity() + s[c] * (T.linear() - Eigen::Matrix3d::Identity());
    ob.b[static_cast<std::size_t>(c)] = s[c] * T.translation();
  }
  ob.groups = &P.groups;
  ob.freeControls = &P.freeControls;
  ob.split = &P.split;
  ob.goals = &P.goals;
  ob.gamma = &P.gamma;
  ob.x0 = &x0_;
  ob.xd = &xd_;
  ob.alpha = options_.alpha;
  ob.beta = options_.beta;
  ob.mu = options_.mu;
  ob.dataWeight = 1.0 / (ell_ * ell_);
  ob.profile = options_.profile;
  ob.offset = P.split.offset(ob.x);
  ob.w.resize(P.split.varPlan.nTargets());
  ob.p.resize(3 * k);
  const std::size_t n = P.groups.size();
  std::vector<double> y(n);
  for (std::size_t g = 0; g < n; ++g) {
    const int i = P.groups[g][0];
    y[g] = std::clamp(xd_[i] - x0_[i], P.yLo[g], P.yHi[g]);
  }
  st.setupMs = total.ms();

  double f = 0.0, gnEvalMs = 0.0, gnLastStep = -1.0;
  std::vector<char> kinked(n, 0);
  std::vector<double> stepv = P.step;
  Eigen::MatrixXd H;
  if (n > 0 && options_.predictorSteps > 0) {
    Stopwatch gn;
    ob.gaussNewton(y, P.yLo, P.yHi, P.keys, options_.predictorSteps, 0.1 * options_.xTolerance,
                   2.0 * options_.xTolerance, H, gnLastStep, kinked);
    st.predictorMs = gn.ms();
    gnEvalMs = ob.activationMs + ob.productMs;
    st.predictorEvaluations = ob.evaluations;
    ob.evaluations = 0;
    for (std::size_t g = 0; g < n; ++g) stepv[g] = std::min(P.step[g], options_.predictorStep);
  }
  Stopwatch opt;
  auto bobyqa = [&](unsigned dim, nlopt_func func, void* data, const double* lo, const double* hi, const double* step,
                    double xtol, double* v) {
    std::unique_ptr<nlopt_opt_s, NloptDeleter> o(nlopt_create(NLOPT_LN_BOBYQA, dim));
    FPLAY_ASSERT(o != nullptr, "nlopt_create(LN_BOBYQA) failed");
    nlopt_set_lower_bounds(o.get(), lo);
    nlopt_set_upper_bounds(o.get(), hi);
    nlopt_set_min_objective(o.get(), func, data);
    nlopt_set_xtol_abs1(o.get(), xtol);
    if (options_.fTolerance > 0) nlopt_set_ftol_rel(o.get(), options_.fTolerance);
    nlopt_set_maxeval(o.get(), options_.maxEvaluations);
    nlopt_set_initial_step(o.get(), step);
    st.nloptResult = static_cast<int>(nlopt_optimize(o.get(), v, &f));
    if (st.nloptResult < 0 && st.nloptResult != NLOPT_ROUNDOFF_LIMITED)
      throw AssertionError("Manipulator: BOBYQA failed with nlopt_result " + std::to_string(st.nloptResult) + " (" +
                           nlopt_result_to_string(static_cast<nlopt_result>(st.nloptResult)) + ")");
  };
  bool done = false;
  if (n > 0 && options_.precondition && H.rows() == static_cast<Eigen::Index>(n)) {
    // Groups strictly inside their bounds at y* are whitened; the others stay at their bounds, and so do groups
    // resting in a V-shaped kink of f (BOBYQA's quadratic models converge slowly there).
    Whitened wz;
    wz.ob = &ob;
    wz.ystar = y;
    wz.lo = P.yLo;
    wz.hi = P.yHi;
    for (std::size_t g = 0; g < n; ++g) {
      const double room = 1e-9 * (P.yHi[g] - P.yLo[g]);
      if (y[g] > P.yLo[g] + room && y[g] < P.yHi[g] - room && !kinked[g]) wz.free.push_back(static_cast<Eigen::Index>(g));
    }
    const Eigen::Index m = static_cast<Eigen::Index>(wz.free.size());
    if (m > 0) {
      Eigen::MatrixXd HF(m, m);
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b) HF(a, b) = H(wz.free[a], wz.free[b]);
      const double ridge = 1e-6 * HF.diagonal().maxCoeff();  // keeps data-only problems (no regularizer) finite
      HF.diagonal().array() += ridge;
      const Eigen::LLT<Eigen::MatrixXd> llt(HF);
      if (llt.info() == Eigen::Success) {
        // W = L⁻ᵀ (upper triangular): y − y* = W z, and zᵀz = (y − y*)ᵀ H (y − y*).
        wz.W = llt.matrixU().solve(Eigen::MatrixXd::Identity(m, m));
        // ‖Δy‖ <= ‖Δz‖ / sqrt(λ_min(H)), and λ_min >= the regularizers' diagonal 2(α+β+µ)·|group| + the ridge:
        // BOBYQA stops at xTolerance·sqrt(that) in z. Its first trust region is the predictor's last step (the
        // remaining error of a converging Gauss–Newton iteration is smaller), else a tenth of ‖z‖ ~ sqrt(2 E).
        std::size_t smallest = P.groups[static_cast<std::size_t>(wz.free[0])].size();
        for (Eigen::Index g : wz.free) smallest = std::min(smallest, P.groups[static_cast<std::size_t>(g)].size());
        const double lmin = 2.0 * (options_.alpha + options_.beta + options_.mu) * static_cast<double>(smallest) + ridge;
        const double ztol = options_.xTolerance * std::sqrt(lmin);
        const double E0 = ob.value(y.data());
        st.predictorObjective = E0;
        st.whitened = static_cast<int>(m);
        const double zr = std::max(10.0 * ztol, std::min(1.0, gnLastStep >= 0 ? gnLastStep : 0.1 * std::sqrt(2.0 * E0)));
        const double Z = 100.0 * (std::sqrt(2.0 * E0) + 1.0);
        std::vector<double> z(static_cast<std::size_t>(m), 0.0), zlo(static_cast<std::size_t>(m), -Z),
            zhi(static_cast<std::size_t>(m), Z), zstep(static_cast<std::size_t>(m), zr);
        bobyqa(static_cast<unsigned>(m), whitenedThunk, &wz, zlo.data(), zhi.data(), zstep.data(), ztol, z.data());
        wz.map(z.data());
        y = wz.y;
        ob.setVariables(y.data());
        done = true;
      }
    }
  }
  if (n > 0 && !done) {
    bobyqa(static_cast<unsigned>(n), objectiveThunk, &ob, P.yLo.data(), P.yHi.data(), stepv.data(), options_.xTolerance,
           y.data());
    // nlopt_optimize leaves y at the best point found.
    ob.setVariables(y.data());
  } else if (n == 0) {
    f = ob.value(y.data());
  }
  const double optMs = opt.ms();
  st.evaluations = ob.evaluations;
  st.objective = f;
  st.activationMs = ob.activationMs;
  st.productMs = ob.productMs;
  if (options_.profile) {
    const double evalMs = ob.activationMs + ob.productMs;
    st.predictorMs = std::max(0.0, st.predictorMs - gnEvalMs);
    st.optimizerMs = std::max(0.0, optMs - (evalMs - gnEvalMs));
  } else {
    st.optimizerMs = optMs;
  }

  x_ = ob.x;
  xd_ = x_;  // xd is set on every drag event
  goal_ = m;
  dragged_ = true;
  ++events_;
  st.residual = (handleModel_.positions(x_).segment<3>(0) - m).norm();
  st.ms = total.ms();
  return SolveResult{x_, st};
}

ManipulationRecord Manipulator::release(bool keepAsPin) {
  if (!active_) throw InvalidInput("Manipulator::release: no active manipulation");
  ManipulationRecord r;
  r.vertex = handle_;
  r.before = x0_;
  r.after = x_;
  r.events = events_;
  active_ = false;
  retireProblem();
  if (keepAsPin) addPin(handle_, x_);
  return r;
}

int Manipulator::addPin(int vertex, const Eigen::VectorXd& x) {
  checkVertexAndPose("Manipulator::addPin", vertex, x, rig_);
  Pin pin;
  pin.vertex = vertex;
  pin.goal = HandleModel(rig_, *op_, {vertex}).positions(x);
  auto it = std::find_if(pins_.begin(), pins_.end(), [&](const Pin& p) { return p.vertex == vertex; });
  if (it != pins_.end()) {
    pin.id = it->id;
    *it = pin;
  } else {
    pin.id = nextPinId_++;
    pins_.push_back(pin);
  }
  if (active_) rebuild();
  return pin.id;
}

void Manipulator::removePin(int id) {
  auto it = std::find_if(pins_.begin(), pins_.end(), [&](const Pin& p) { return p.id == id; });
  if (it == pins_.end()) throw InvalidInput("Manipulator::removePin: id: expected a pin's id, got " + std::to_string(id));
  pins_.erase(it);
  if (active_) rebuild();
}

void Manipulator::clearPins() {
  pins_.clear();
  if (active_) rebuild();
}

Eigen::Vector3d Manipulator::handlePosition() const {
  if (handle_ < 0) throw InvalidInput("Manipulator::handlePosition: no handle was clicked");
  return handleModel_.positions(x_).segment<3>(0);
}

Eigen::Vector3d Manipulator::mirrorPosition() const {
  if (mirror_ < 0) throw InvalidInput("Manipulator::mirrorPosition: the handle has no mirror (symmetry off or on the plane)");
  if (problem_) return problem_->model.positions(x_).segment<3>(3);  // constraint 1 is the mirror
  return HandleModel(rig_, *op_, {mirror_}).positions(x_);
}

std::vector<ActiveShape> Manipulator::activeShapes() const {
  std::vector<ActiveShape> out;
  for (int i : S_) {
    ActiveShape a;
    a.control = i;
    a.name = rig_.rules.controls[static_cast<std::size_t>(i)];
    a.importance = importance_[i];
    a.value = x_.size() > i ? x_[i] : 0.0;
    out.push_back(a);
  }
  return out;
}

Eigen::VectorXf Manipulator::influenceTint() const {
  if (!active_) throw InvalidInput("Manipulator::influenceTint: no active manipulation");
  std::vector<int> S = S_;
  if (problem_)
    for (int c : problem_->freeControls)
      if (std::find(S.begin(), S.end(), c) == S.end()) S.push_back(c);
  Eigen::VectorXf tint = core::influenceTint(rig_, *op_, x_, S, lower_, upper_);
  if (drivesJaw_) tint = tint.cwiseMax(rig_.jaw.skinWeights);
  return tint;
}

}  // namespace fplay::core
