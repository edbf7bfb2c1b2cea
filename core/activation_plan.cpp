// activation_plan.cpp — f(x) for a subset of targets in double precision (formulas in activation_plan.h).
#include "core/activation_plan.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {
/// Hat neighbours (a, b) of every in-between target, from the keys of its control sorted by w0 (rig_rules.cpp).
std::vector<std::pair<double, double>> hatNeighbours(const RigRules& rules) {
  struct Key {
    int control;
    float w0;
    int target;
  };
  std::vector<Key> keys;
  for (int j = 0; j < rules.nTargets(); ++j) {
    const TargetRule& r = rules.targets[static_cast<std::size_t>(j)];
    if (r.kind == TargetKind::InBetween) keys.push_back({r.control, r.w0, j});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.control != b.control ? a.control < b.control : a.w0 < b.w0;
  });
  std::vector<std::pair<double, double>> ab(static_cast<std::size_t>(rules.nTargets()), {0.0, 1.0});
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const float a = (i > 0 && keys[i - 1].control == keys[i].control) ? keys[i - 1].w0 : 0.0f;
    const float b = (i + 1 < keys.size() && keys[i + 1].control == keys[i].control) ? keys[i + 1].w0 : 1.0f;
    ab[static_cast<std::size_t>(keys[i].target)] = {a, b};
  }
  return ab;
}

inline double factorValue(const ActivationPlan::Factor& f, const double* x) {
  const double xc = x[f.control];
  if (!f.hat) return xc;
  if (xc >= f.a && xc <= f.w0) return (xc - f.a) / (f.w0 - f.a);
  if (xc > f.w0 && xc <= f.b) return (f.b - xc) / (f.b - f.w0);
  return 0.0;
}
}  // namespace

ActivationPlan::ActivationPlan(const RigRules& rules, std::vector<int> targets)
    : targets_(std::move(targets)), nControls_(rules.nControls()) {
  const int T = rules.nTargets(), C = rules.nControls();
  std::vector<char> seen(static_cast<std::size_t>(T), 0);
  for (int j : targets_) {
    if (j < 0 || j >= T)
      throw InvalidInput("ActivationPlan: target index: expected 0.." + std::to_string(T - 1) + ", got " +
                         std::to_string(j));
    if (seen[static_cast<std::size_t>(j)])
      throw InvalidInput("ActivationPlan: target " + std::to_string(j) + ": expected each target once, got it twice");
    seen[static_cast<std::size_t>(j)] = 1;
  }
  const auto ab = hatNeighbours(rules);
  auto elementary = [&](int j, int owner) {
    const TargetRule& r = rules.targets[static_cast<std::size_t>(j)];
    if (r.kind == TargetKind::Corrective || r.control < 0 || r.control >= C)
      throw InvalidInput("ActivationPlan: target " + std::to_string(owner) + ": expected a Primary/InBetween with a " +
                         "control in 0.." + std::to_string(C - 1) + " (call validateRules first), got target " +
                         std::to_string(j));
    Factor f;
    f.control = r.control;
    if (r.kind == TargetKind::InBetween) {
      f.hat = true;
      f.w0 = r.w0;
      f.a = ab[static_cast<std::size_t>(j)].first;
      f.b = ab[static_cast<std::size_t>(j)].second;
    }
    return f;
  };
  for (int j : targets_) {
    const TargetRule& r = rules.targets[static_cast<std::size_t>(j)];
    if (r.kind == TargetKind::Corrective) {
      for (int d : r.drivers) {
        if (d < 0 || d >= T)
          throw InvalidInput("ActivationPlan: target " + std::to_string(j) + ": driver index expected 0.." +
                             std::to_string(T - 1) + ", got " + std::to_string(d));
        factors_.push_back(elementary(d, j));
      }
    } else {
      factors_.push_back(elementary(j, j));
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
