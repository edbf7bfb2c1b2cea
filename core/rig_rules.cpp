// rig_rules.cpp — w = f(x): primaries, in-between hats and corrective products (formulas in rig_rules.h).
#include "core/rig_rules.h"

#include <algorithm>
#include <cmath>

#include "core/control_values.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {

struct InBetweenKey {
  int control;
  float w0;
  int target;
};

/// Per-thread scratch so the per-frame path allocates nothing after the first call.
std::vector<InBetweenKey>& scratchKeys() {
  thread_local std::vector<InBetweenKey> keys;
  return keys;
}

}  // namespace

void activate(const RigRules& rules, const Eigen::VectorXf& x, Eigen::VectorXf& w) {
  const int C = rules.nControls(), T = rules.nTargets();
  requireControlValues(rules, x, "activate");
  if (w.size() != T) w.resize(T);

  // Pass 1: primaries; collect in-betweens.
  std::vector<InBetweenKey>& keys = scratchKeys();
  keys.clear();
  for (int j = 0; j < T; ++j) {
    const TargetRule& r = rules.targets[j];
    if (r.kind != TargetKind::Corrective && (r.control < 0 || r.control >= C))
      throw InvalidInput("activate: target " + std::to_string(j) + ": control index expected 0.." + std::to_string(C - 1) +
                         ", got " + std::to_string(r.control) + " (call validateRules first)");
    switch (r.kind) {
      case TargetKind::Primary:
        w[j] = x[r.control];
        break;
      case TargetKind::InBetween:
        keys.push_back({r.control, r.w0, j});
        w[j] = 0.0f;
        break;
      case TargetKind::Corrective:
        w[j] = 0.0f;
        break;
    }
  }

  // Pass 2: in-between hats. Sorted by (control, w0): the neighbours of a key are the adjacent keys of the same
  // control, or 0 / 1 at the ends.
  if (!keys.empty()) {
    std::sort(keys.begin(), keys.end(), [](const InBetweenKey& a, const InBetweenKey& b) {
      return a.control != b.control ? a.control < b.control : a.w0 < b.w0;
    });
    const std::size_t K = keys.size();
    for (std::size_t i = 0; i < K; ++i) {
      const InBetweenKey& k = keys[i];
      const float a = (i > 0 && keys[i - 1].control == k.control) ? keys[i - 1].w0 : 0.0f;
      const float b = (i + 1 < K && keys[i + 1].control == k.control) ? keys[i + 1].w0 : 1.0f;
      const float xc = x[k.control];
      float h = 0.0f;
      if (xc >= a && xc <= k.w0)
        h = (xc - a) / (k.w0 - a);
      else if (xc > k.w0 && xc <= b)
        h = (b - xc) / (b - k.w0);
      w[k.target] = h;
    }
  }

  // Pass 3: correctives (drivers are primaries or in-betweens, all final now).
  for (int j = 0; j < T; ++j) {
    const TargetRule& r = rules.targets[j];
    if (r.kind != TargetKind::Corrective) continue;
    float p = 1.0f;
    for (int d : r.drivers) {
      if (d < 0 || d >= T || rules.targets[d].kind == TargetKind::Corrective)
        throw InvalidInput("activate: target " + std::to_string(j) + ": driver " + std::to_string(d) +
                           " is not a Primary/InBetween target index (call validateRules first)");
      p *= w[d];
    }
    w[j] = p;
  }
}

Eigen::VectorXf activate(const RigRules& rules, const Eigen::VectorXf& x) {
  Eigen::VectorXf w;
  activate(rules, x, w);
  return w;
}

int RigRules::controlIndex(const std::string& name) const {
  for (std::size_t c = 0; c < controls.size(); ++c)
    if (controls[c] == name) return static_cast<int>(c);
  return -1;
}

RigRules allPrimaryRules(const std::vector<std::string>& targetNames) {
  RigRules r;
  r.controls = targetNames;
  r.targets.resize(targetNames.size());
  for (std::size_t j = 0; j < targetNames.size(); ++j) {
    r.targets[j].kind = TargetKind::Primary;
    r.targets[j].control = static_cast<int>(j);
  }
  return r;
}

void validateRules(const RigRules& rules, const std::vector<std::string>& targetNames, const std::string& where) {
  const int C = rules.nControls(), T = rules.nTargets();
  if (static_cast<int>(targetNames.size()) != T)
    throw InvalidInput(where + ": rules: expected " + std::to_string(targetNames.size()) +
                       " target rules (one per target name), got " + std::to_string(T));
  for (int c = 0; c < C; ++c) {
    if (rules.controls[c].empty()) throw InvalidInput(where + ": control " + std::to_string(c) + ": expected a name, got \"\"");
    for (int c2 = 0; c2 < c; ++c2)
      if (rules.controls[c2] == rules.controls[c])
        throw InvalidInput(where + ": control " + std::to_string(c) + ": expected unique names, got duplicate '" +
                           rules.controls[c] + "'");
  }
  auto tname = [&](int j) { return "target " + std::to_string(j) + " '" + targetNames[j] + "'"; };
  auto checkControl = [&](int j, int c) {
    if (c < 0 || c >= C)
      throw InvalidInput(where + ": " + tname(j) + ": control index expected 0.." + std::to_string(C - 1) + ", got " +
                         std::to_string(c));
  };
  for (int j = 0; j < T; ++j) {
    const TargetRule& r = rules.targets[j];
    switch (r.kind) {
      case TargetKind::Primary:
        checkControl(j, r.control);
        break;
      case TargetKind::InBetween:
        checkControl(j, r.control);
        if (!std::isfinite(r.w0) || r.w0 <= 0.0f || r.w0 >= 1.0f)
          throw InvalidInput(where + ": " + tname(j) + ": in-between w0 expected in (0,1), got " + describe(r.w0));
        for (int j2 = 0; j2 < j; ++j2) {
          const TargetRule& o = rules.targets[j2];
          if (o.kind == TargetKind::InBetween && o.control == r.control && o.w0 == r.w0)
            throw InvalidInput(where + ": " + tname(j) + ": in-between w0 " + describe(r.w0) + " of control '" +
                               rules.controls[r.control] + "' duplicates " + tname(j2));
        }
        break;
      case TargetKind::Corrective:
        if (r.drivers.size() < 2)
          throw InvalidInput(where + ": " + tname(j) + ": corrective expected >= 2 drivers, got " +
                             std::to_string(r.drivers.size()));
        for (int d : r.drivers) {
          if (d < 0 || d >= T)
            throw InvalidInput(where + ": " + tname(j) + ": driver index expected 0.." + std::to_string(T - 1) + ", got " +
                               std::to_string(d));
          if (rules.targets[d].kind == TargetKind::Corrective)
            throw InvalidInput(where + ": " + tname(j) + ": driver " + tname(d) +
                               " expected a Primary or InBetween target, got a Corrective");
        }
        break;
    }
  }
}

}  // namespace fplay::core
