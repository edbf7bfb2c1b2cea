// activation_plan.cpp — f(x) for a subset of targets in double precision (formulas in activation_plan.h).
#include "core/activation_plan.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {
inline double factorValue(const ActivationPlan::Factor& f, const double* x) {
  const double xc = x[f.control];
  return f.hat ? hatWeight(xc, f.a, f.w0, f.b) : xc;
}
}  // namespace

ActivationPlan::ActivationPlan(const RigRules& rules, std::vector<int> targets)
    : ActivationPlan(compileActivation(rules, JawRig()), std::move(targets)) {}

ActivationPlan::ActivationPlan(const ActivationTable& table, std::vector<int> targets)
    : targets_(std::move(targets)), nControls_(table.nControls) {
  const int T = table.nTargets;
  std::vector<char> seen(static_cast<std::size_t>(T), 0);
  for (int j : targets_) {
    if (j < 0 || j >= T)
      throw InvalidInput("ActivationPlan: target index: expected 0.." + std::to_string(T - 1) + ", got " +
                         std::to_string(j));
    if (seen[static_cast<std::size_t>(j)])
      throw InvalidInput("ActivationPlan: target " + std::to_string(j) + ": expected each target once, got it twice");
    seen[static_cast<std::size_t>(j)] = 1;
  }
  // A Primary or InBetween target of the table as one factor (its neighbours a, b resolved by compileActivation).
  auto direct = [&](int j) {
    Factor f;
    f.control = table.control[static_cast<std::size_t>(j)];
    if (table.kind[static_cast<std::size_t>(j)] == static_cast<std::int32_t>(ActivationKind::InBetween)) {
      f.hat = true;
      f.a = table.a[static_cast<std::size_t>(j)];
      f.w0 = table.w0[static_cast<std::size_t>(j)];
      f.b = table.b[static_cast<std::size_t>(j)];
    }
    return f;
  };
  for (int j : targets_) {
    if (table.kind[static_cast<std::size_t>(j)] == static_cast<std::int32_t>(ActivationKind::Corrective)) {
      for (int i = table.driverBegin[static_cast<std::size_t>(j)]; i < table.driverBegin[static_cast<std::size_t>(j) + 1]; ++i)
        factors_.push_back(direct(table.drivers[static_cast<std::size_t>(i)]));
    } else {
      factors_.push_back(direct(j));
    }
    offsets_.push_back(static_cast<int>(factors_.size()));
  }
}

void ActivationPlan::evaluate(const double* x, double* w) const {
  const std::size_t K = targets_.size();
  for (std::size_t k = 0; k < K; ++k) {
    const Factor* f = factors_.data() + offsets_[k];
    const Factor* end = factors_.data() + offsets_[k + 1];
    double p = factorValue(*f, x);
    for (++f; f != end; ++f) p *= factorValue(*f, x);
    w[k] = p;
  }
}

Eigen::VectorXd ActivationPlan::evaluate(const Eigen::VectorXd& x) const {
  if (x.size() != nControls_)
    throw InvalidInput("ActivationPlan::evaluate: x: expected " + std::to_string(nControls_) + " control values, got " +
                       std::to_string(x.size()));
  for (Eigen::Index c = 0; c < x.size(); ++c)
    if (!std::isfinite(x[c]))
      throw InvalidInput("ActivationPlan::evaluate: control " + std::to_string(c) + ": expected a finite value, got " +
                         describe(x[c]));
  Eigen::VectorXd w(nTargets());
  evaluate(x.data(), w.data());
  return w;
}

bool ActivationPlan::dependsOn(int k, int c) const {
  for (const Factor* f = factorsBegin(k); f != factorsEnd(k); ++f)
    if (f->control == c) return true;
  return false;
}

}  // namespace fplay::core
