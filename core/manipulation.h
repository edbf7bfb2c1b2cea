// manipulation.h — direct manipulation (paper section 4): pick a vertex (the handle), drag it, and solve for the
// controls x that bring it to the goal m. Double precision throughout; NLopt's BOBYQA [Powell 2009] as in the paper,
// preconditioned and warm-started (below).
//
// [SECTION] Formulation (paper 4.2, with the symbols of the paper)
//   min_x  ½ Σ_c γ_c ‖o_c(x) − m_c‖² / ℓ²  +  α‖x − x0‖²  +  β‖x − xd‖²  +  µ‖x‖²      lower ≤ x ≤ upper
//   o_c(x) = LBS_jaw(n_c + B̄_c f(x))   (handle_model.h: B̄ = the constrained vertices' rows of the ACTIVE
//            representation, BlendshapeOperator::vertexRows, never a dense copy of B; f = in-betweens and
//            correctives; the jaw LBS as in the evaluated frame)
//   c      = the dragged handle (γ = 1), its mirror when symmetry is on (γ = 1), every pin (γ = pinWeight)
//   x0     = x at click; xd = the solution of the previous drag event (set on every solved drag event)
//   α, β, µ = 0.3, 0.6, 0.001 (the paper's values). The sums over x run over the free controls only.
//   ℓ      = the length unit of the data term (beyond the paper, which has ℓ = 1 mesh unit): the regularizers are
//            in control units and the data term in length², so with ℓ = 1 how much the handle lags its goal
//            depends on the mesh's units (a 1 cm shape on a cm rig follows only ~1/3 of a drag on the first event).
//            Default ℓ = c_max / 10, a tenth of the handle's range of motion (influence.h): the handle tracks a
//            reachable goal to ~98% on the first event and ~99.4% at rest, on any mesh scale, and the
//            regularizers mostly choose among the poses that reach it (the under-constrained directions).
// Free controls (paper 4.1 / 4.3): the active set S(t) of the handle (influence.h), never the jaw controls.
// Every other control keeps its value. The jaw is solved apart (jaw_rbf.h): when the handle's jaw skin weight is
// >= jawRegion, the RBF maps the drag to jaw parameters first, then the rest of the face follows the non-jaw solve
// with the jaw fixed at its new pose. Bounds: options.lower/upper (default [0, 1], the rig's nominal range),
// widened to contain x0.
//
// [SECTION] Beyond the paper
//   symmetry  the mirror handle (rig_symmetry.h) gets the mirrored goal m' = o_h'(x0) + R(m − o_h(x0)) and paired
//             controls move together: x_i − x0_i = x_mirror(i) − x0_mirror(i) (one BOBYQA variable per pair), so a
//             symmetric rig gets a mirror-symmetric edit even from an asymmetric starting pose.
//   pins      constrained vertices with fixed goals (their position when pinned): each adds its rows to B̄ and
//             its goal to m, weighted by pinWeight, so it stays put while another handle is dragged.
//   latest goal only: postGoal() may be called for every mouse event from any thread; solvePending() solves the
//             most recent goal once and drops the ones it replaced (never queued).
//
// [SECTION] The solve of one drag event (beyond the paper: how BOBYQA is made fast enough; measured in
// docs/benchmarks.md). Plain BOBYQA (the paper's method) needs hundreds to thousands of evaluations per event here:
// with ℓ the data term is stiff against the regularizers (curvature ratio ~10²–10⁵ with pins), and the in-between
// hats make f piecewise linear, so the optimum often rests on a kink where its quadratic models fit poorly.
//   1. predictor: up to predictorSteps Gauss–Newton steps from xd (box_qp.h per step, each control restricted to
//      its current linear piece between hat keys, one-sided slopes at a key, backtracking); controls at a bound
//      or resting in a V-shaped kink stay there.
//   2. BOBYQA (NLopt LN_BOBYQA) on the other controls in coordinates whitened by the predictor's Gauss–Newton
//      Hessian H = LLᵀ: x = clamp(x* + L⁻ᵀ z), so E ≈ E* + ½‖z − z*‖² is well conditioned; it starts from the
//      predictor's point with a trust region of the predictor's last step and stops at xTolerance in x.
// precondition = false and predictorSteps = 0 give the paper's plain BOBYQA on x (initialStep, xTolerance).
//
// [SECTION] What the window does per mouse event (phase 2 of issue 9; the API is designed for it)
//   press (no modifier)   hit = MeshBvh::raycast(ray) (mesh_bvh.h, refit to the drawn positions) → click(hit.vertex, x)
//   press with Shift      addPin(hit.vertex, x)
//   motion while dragging postGoal(goalOnDragPlane(rayOrigin, rayDir, clickPosition(), viewDir))
//   every frame           if (auto r = solvePending()) the pose becomes r->x; handlePosition() / goal() for the sphere
//   Ctrl+drag             setInfluence(t) → activeShapes() (the panel), influenceTint() (the red tint)
//   release               release(shift) → ManipulationRecord {x0 → x} (one undo step; shift keeps it as a pin)
//   representation switch setOperator(M)
// Threading: postGoal() is thread-safe; every other call comes from one thread at a time.
//
// Cost per drag event, n = free variables, k = constrained vertices, T' = targets that touch the constrained rows
// and depend on the free controls: each model evaluation O(Σ factors of T' + 3k·T'); the predictor (n + 1 + a few)
// evaluations and an O(n³) QP per step; BOBYQA 2n + 1 evaluations for its first model, then one per iteration, and
// O(n²)–O(n³) algebra per iteration. Median 0.06 ms (ICT) and 0.4–1 ms (104 primaries) on one core here.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/handle_model.h"
#include "core/jaw_rbf.h"
#include "core/rig.h"
#include "core/rig_symmetry.h"

namespace fplay::core {

struct ManipulationOptions {
  // [SECTION] objective (paper 4.2)
  double alpha = 0.3;         ///< weight of ‖x − x0‖², >= 0
  double beta = 0.6;          ///< weight of ‖x − xd‖², >= 0
  double mu = 0.001;          ///< weight of ‖x‖², >= 0
  double pinWeight = 1000.0;  ///< γ of each pin's data term, > 0
  double lengthScale = -1.0;  ///< ℓ in mesh units, > 0; <= 0: c_max · autoLengthFraction of the clicked handle
  double autoLengthFraction = 0.1;  ///< in (0, 1]
  // [SECTION] region of influence (paper 4.3)
  double influence = 1.0;     ///< t in [0, 1]
  double minImportance = 1e-3;  ///< ε of influence.h, in [0, 1]
  // [SECTION] beyond the paper
  bool symmetry = false;
  double jawRegion = 0.5;     ///< handles with jaw skin weight >= this drive the jaw, in (0, 1]
  // [SECTION] the solver (above: predictor, then preconditioned BOBYQA)
  double initialStep = 0.05;  ///< plain BOBYQA's initial trust-region radius in control units, > 0
  double xTolerance = 1e-5;   ///< stop when a step changes every control by less than this, > 0
  double fTolerance = 0.0;    ///< and/or when a step changes E by less than this fraction of |E|, >= 0 (0 = off)
  int maxEvaluations = 4000;  ///< per drag event, >= 1
  int predictorSteps = 10;    ///< at most this many Gauss–Newton warm-start steps before BOBYQA (0 = off), >= 0
  double predictorStep = 1e-4;  ///< BOBYQA's initial step after the predictor (precondition off), > 0
  bool precondition = true;   ///< BOBYQA in coordinates whitened by the predictor's Gauss–Newton Hessian
  bool profile = false;       ///< time f(x) and the B̄ products inside the objective (SolveStats)
  // [SECTION] bounds: nControls values each, or empty for [0, 1]
  Eigen::VectorXd lower, upper;

  /// InvalidInput naming the field, the valid range and the value.
  void validate(int nControls) const;
};

/// What one solve did (SolveStats::evaluations = BOBYQA iterations: one objective evaluation each).
struct SolveStats {
  int evaluations = 0;
  int predictorEvaluations = 0;  ///< model evaluations of the Gauss–Newton warm start (n + 1 per step)
  int variables = 0;            ///< BOBYQA's n (pairs count once with symmetry)
  int constraints = 0;          ///< constrained vertices (handle, mirror, pins)
  int varTargets = 0;           ///< targets re-evaluated per objective call
  bool jaw = false;             ///< the jaw RBF ran
  int nloptResult = 0;          ///< nlopt_result (> 0 success)
  double ms = 0;                ///< wall time of the whole solve
  double setupMs = 0;           ///< jaw RBF, offsets, goals
  double activationMs = 0;      ///< f(x) in every model evaluation, predictor's and BOBYQA's (profile only)
  double productMs = 0;         ///< B̄ products, jaw skinning and residuals in every model evaluation (profile only)
  double predictorMs = 0;       ///< Gauss–Newton warm start (with profile: its own algebra only, J and the QP)
  double optimizerMs = 0;       ///< the BOBYQA call (with profile: its own algebra only)
  double residual = 0;          ///< ‖o_h(x) − m‖ of the dragged handle after the solve
  double objective = 0;
  double predictorObjective = 0;  ///< E after the Gauss–Newton warm start (BOBYQA's start)
  int whitened = 0;             ///< BOBYQA variables after preconditioning (groups strictly inside their bounds)
};

/// One shape of the active set S, for the panel the paper's artists asked for.
struct ActiveShape {
  int control = -1;
  std::string name;
  double importance = 0;  ///< c_i (mesh units)
  double value = 0;       ///< current x_i
};

struct Pin {
  int id = -1;
  int vertex = -1;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
};

/// One whole manipulation (click … release), an undo step.
struct ManipulationRecord {
  int vertex = -1;
  Eigen::VectorXd before;  ///< x0
  Eigen::VectorXd after;   ///< x at release
  int events = 0;          ///< drag events solved
};

struct SolveResult {
  Eigen::VectorXd x;
  SolveStats stats;
};

/// The point where the ray origin + s·dir meets the drag plane through `point` with normal `viewDir` (the plane
/// facing the camera): the goal m of a mouse position. A ray parallel to the plane returns `point`.
Eigen::Vector3d goalOnDragPlane(const Eigen::Vector3d& rayOrigin, const Eigen::Vector3d& rayDir,
                                const Eigen::Vector3d& point, const Eigen::Vector3d& viewDir);

class Manipulator {
 public:
  /// rig must outlive the manipulator, and so must M until setOperator() replaces it. Trains the jaw RBF (jaw_rbf.h)
  /// through M; finds the rig's symmetry (rig_symmetry.h) when options.symmetry (else on first use).
  Manipulator(const Rig& rig, const BlendshapeOperator& M, const ManipulationOptions& options = ManipulationOptions());
  ~Manipulator();
  Manipulator(const Manipulator&) = delete;
  Manipulator& operator=(const Manipulator&) = delete;

  // [SECTION] configuration
  /// The representation changed (the player switched it): rows and the jaw RBF are taken from M from now on.
  void setOperator(const BlendshapeOperator& M);
  /// Validated; an active manipulation continues with the new options (S, pins, symmetry rebuilt).
  void setOptions(const ManipulationOptions& options);
  const ManipulationOptions& options() const { return options_; }
  /// options.influence = t (Ctrl+drag); an active manipulation re-solves its latest goal on solvePending().
  void setInfluence(double t);

  // [SECTION] one manipulation
  /// Starts a manipulation at handle `vertex` (0..V-1) from pose x (nControls finite values): x0 = xd = x. A
  /// manipulation still active is released first.
  void click(int vertex, const Eigen::VectorXd& x);
  bool active() const { return active_; }
  /// The goal of the latest mouse event. Thread-safe; never blocks on a solve.
  void postGoal(const Eigen::Vector3d& m);
  /// Solves the most recent goal posted since the last solve (the ones it replaced are dropped); nullopt when
  /// nothing new was posted or no manipulation is active.
  std::optional<SolveResult> solvePending();
  /// postGoal(m) then solvePending(): the synchronous form for scripts and tests.
  SolveResult drag(const Eigen::Vector3d& m);
  /// Ends the manipulation; keepAsPin pins the handle where it is now. Returns the undo record.
  ManipulationRecord release(bool keepAsPin = false);

  // [SECTION] pins
  /// Pins vertex at its position o_v(x) (x: nControls values); replaces a pin on the same vertex. Returns its id.
  int addPin(int vertex, const Eigen::VectorXd& x);
  void removePin(int id);  ///< unknown id → InvalidInput
  void clearPins();
  const std::vector<Pin>& pins() const { return pins_; }

  // [SECTION] state for the UI
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& x0() const { return x0_; }
  int handleVertex() const { return handle_; }
  int mirrorVertex() const { return mirror_; }  ///< −1 without symmetry, or for a handle on the plane
  bool drivesJaw() const { return drivesJaw_; }
  Eigen::Vector3d clickPosition() const { return clickPos_; }  ///< o_h(x0)
  Eigen::Vector3d goal() const { return goal_; }                ///< the latest solved goal
  Eigen::Vector3d handlePosition() const;                       ///< o_h(x) now
  Eigen::Vector3d mirrorPosition() const;                       ///< o_h'(x) now (mirrorVertex() >= 0)
  /// c per control at x0 for the current handle (0 for jaw controls and non-candidates).
  const Eigen::VectorXd& importance() const { return importance_; }
  /// ℓ of the current manipulation (options.lengthScale, or the automatic value).
  double lengthScale() const { return ell_; }
  /// S(t) with importance and current value, by decreasing importance.
  std::vector<ActiveShape> activeShapes() const;
  /// τ per vertex in [0, 1] (influence.h), one apply of the representation; the jaw region (skin weights) joins
  /// it when the handle drives the jaw.
  Eigen::VectorXf influenceTint() const;

  const JawRbf& jawRbf() const { return jawRbf_; }
  const RigSymmetry& symmetry();
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  struct Problem;
  void clickState();  ///< handle model (when the handle or the operator changed), click position and importance at x0
  void retireProblem();  ///< problem_ → null, its model kept as spareModel_
  void rebuild();     ///< constraints and variables from the handle, pins, options and S(t)
  SolveResult solve(const Eigen::Vector3d& m);

  const Rig& rig_;
  const BlendshapeOperator* op_;
  ManipulationOptions options_;
  Eigen::VectorXd lower_, upper_;          ///< effective bounds of the manipulation (widened to x0)
  Eigen::VectorXd baseLower_, baseUpper_;  ///< from the options
  std::vector<char> jawControl_;
  JawRbf jawRbf_;
  std::unique_ptr<RigSymmetry> symmetry_;

  // [SECTION] the active manipulation
  bool active_ = false;
  bool dragged_ = false;
  int handle_ = -1, mirror_ = -1, events_ = 0;
  bool drivesJaw_ = false;
  Eigen::VectorXd x0_, xd_, x_;
  Eigen::Vector3d clickPos_ = Eigen::Vector3d::Zero(), mirrorClickPos_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd importance_;
  double ell_ = 1.0;
  std::vector<int> S_;
  HandleModel handleModel_;                ///< the handle alone (positions, importance); kept while the handle and
                                           ///< the operator stay (a re-click at a new pose extracts no rows)
  std::unique_ptr<Problem> problem_;       ///< constraints, variables, split model
  HandleModel spareModel_;                 ///< the last problem's constraint model, kept across release / click so a
                                           ///< re-click with the same constraint vertices reuses its rows

  std::vector<Pin> pins_;
  int nextPinId_ = 1;

  // [SECTION] latest-goal mailbox (postGoal may run on another thread)
  mutable std::mutex mailbox_;
  Eigen::Vector3d pendingGoal_ = Eigen::Vector3d::Zero();
  long long postedSeq_ = 0, solvedSeq_ = 0;
};

}  // namespace fplay::core
