// activation_plan.h — w = f(x) (rig_rules.h) for a chosen subset of targets, in double precision: the inner loop of
// direct manipulation (manipulation.h), where f is evaluated hundreds of times per drag event for the few targets
// that move the handle. rig_rules.h activate() is the float reference; tests/core/activation_plan_test.cpp
// compares the two.
//
// Relation to activation_table.h (the per-frame float table the GPU reads): the rules are walked there once —
// compileActivation resolves every in-between's neighbouring keys (a, b) and every corrective's drivers — and this
// plan is built from that table, and evaluates the same hat (hatWeight<double>, the one copy of its branches). What
// stays here is what the solver needs and the frame does not: a SUBSET of targets in the order the handle's rows
// use, each flattened to its list of factors (so split() can ask which controls a target depends on), in double.
//
// Every target is a product of factors, each factor a function of one control x_c:
//   Primary(c)              1 factor   x_c
//   InBetween(c, w0)        1 factor   hat(x_c; a, w0, b)   a, b = the neighbouring keys of control c (rig_rules.h)
//   Corrective(d_1..d_m)    m factors  the factor of each driver (drivers are primaries or in-betweens)
//   hat(x; a, w0, b) = (x−a)/(w0−a) on [a, w0], (b−x)/(b−w0) on (w0, b], else 0   (rig_rules.cpp's branches)
// so w_j = Π_factors, evaluated in the order the plan lists the targets.
//
// Cost: construction O(T log T) (in-between neighbours); evaluate O(Σ factors of the subset), no allocation.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "core/activation_table.h"
#include "core/rig_rules.h"

namespace fplay::core {

class ActivationPlan {
 public:
  /// One factor of a target's weight: Primary (x_c) or a hat of x_c.
  struct Factor {
    int control = -1;
    bool hat = false;            ///< false: x_c; true: hat(x_c; a, w0, b)
    double a = 0, w0 = 0, b = 1;
  };

  ActivationPlan() = default;
  /// Plan for `targets` (indices into the table's targets, any order, no duplicates; else InvalidInput naming the
  /// index), from a compiled table (compileActivation validated its controls and drivers).
  ActivationPlan(const ActivationTable& table, std::vector<int> targets);
  /// The same through compileActivation(rules, no jaw): a bad control or driver index throws InvalidInput.
  ActivationPlan(const RigRules& rules, std::vector<int> targets);

  /// w[k] = f(x)[targets()[k]]. x: nControls values; w: nTargets() values (overwritten). No checks (hot path).
  void evaluate(const double* x, double* w) const;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& x) const;  ///< checked: x.size() == nControls, finite

  int nTargets() const { return static_cast<int>(targets_.size()); }
  int nControls() const { return nControls_; }
  const std::vector<int>& targets() const { return targets_; }
  /// The factors of targets()[k].
  const Factor* factorsBegin(int k) const { return factors_.data() + offsets_[static_cast<std::size_t>(k)]; }
  const Factor* factorsEnd(int k) const { return factors_.data() + offsets_[static_cast<std::size_t>(k) + 1]; }
  /// True when target k's weight depends on control c.
  bool dependsOn(int k, int c) const;

 private:
  std::vector<int> targets_;
  std::vector<Factor> factors_;
  std::vector<int> offsets_{0};
  int nControls_ = 0;
};

}  // namespace fplay::core
