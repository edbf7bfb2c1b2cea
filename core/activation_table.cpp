// activation_table.cpp — compiling RigRules + JawRig into the flat activation table (formulas in activation_table.h).
#include "core/activation_table.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace fplay::core {

ActivationView ActivationTable::view() const {
  ActivationView v;
  v.nControls = nControls;
  v.nTargets = nTargets;
  v.kind = kind.data();
  v.control = control.data();
  v.a = a.data();
  v.w0 = w0.data();
  v.b = b.data();
  v.driverBegin = driverBegin.data();
  v.drivers = drivers.data();
  return v;
}

ActivationTable compileActivation(const RigRules& rules, const JawRig& jaw) {
  const int C = rules.nControls(), T = rules.nTargets();
  ActivationTable t;
  t.nControls = C;
  t.nTargets = T;
  t.kind.assign(T, 0);
  t.control.assign(T, 0);
  t.a.assign(T, 0.0f);
  t.w0.assign(T, 0.0f);
  t.b.assign(T, 1.0f);
  t.driverBegin.assign(T + 1, 0);
  auto where = [](int j) { return "compileActivation: target " + std::to_string(j); };
  for (int j = 0; j < T; ++j) {
    const TargetRule& r = rules.targets[j];
    t.kind[j] = static_cast<std::int32_t>(r.kind);
    if (r.kind != TargetKind::Corrective) {
      if (r.control < 0 || r.control >= C)
        throw InvalidInput(where(j) + ": control index expected 0.." + std::to_string(C - 1) + ", got " +
                           std::to_string(r.control));
      t.control[j] = r.control;
    }
    if (r.kind == TargetKind::InBetween) {
      // neighbours a < w0 < b among the in-between keys of the same control (0 / 1 at the ends), as activate()
      float a = 0.0f, b = 1.0f;
      for (int k = 0; k < T; ++k) {
        const TargetRule& o = rules.targets[k];
        if (k == j || o.kind != TargetKind::InBetween || o.control != r.control) continue;
        if (o.w0 < r.w0) a = std::max(a, o.w0);
        if (o.w0 > r.w0) b = std::min(b, o.w0);
      }
      t.a[j] = a;
      t.w0[j] = r.w0;
      t.b[j] = b;
    }
    if (r.kind == TargetKind::Corrective)
      for (int d : r.drivers) {
        if (d < 0 || d >= T || rules.targets[d].kind == TargetKind::Corrective)
          throw InvalidInput(where(j) + ": driver " + std::to_string(d) +
                             " is not a Primary/InBetween target index (call validateRules first)");
        t.drivers.push_back(d);
      }
    t.driverBegin[j + 1] = static_cast<std::int32_t>(t.drivers.size());
  }
  if (jaw.present) {
    JawTable& J = t.jaw;
    J.present = 1;
    const Eigen::Vector3f oa = jaw.openAxis.normalized(), sa = jaw.sideAxis.normalized();
    for (int i = 0; i < 3; ++i) {
      J.pivot[i] = jaw.pivot[i];
      J.openAxis[i] = oa[i];
      J.sideAxis[i] = sa[i];
      J.forwardDir[i] = jaw.forwardDir[i];
    }
    J.openAngle = jaw.openAngle;
    J.sideAngle = jaw.sideAngle;
    J.forwardDistance = jaw.forwardDistance;
    J.openControl = jaw.openControl;
    J.leftControl = jaw.leftControl;
    J.rightControl = jaw.rightControl;
    J.forwardControl = jaw.forwardControl;
    for (int c : jaw.controls())
      if (c >= C)
        throw InvalidInput("compileActivation: jaw control index expected < " + std::to_string(C) + ", got " +
                           std::to_string(c));
  }
  return t;
}

void activate(const ActivationTable& table, const float* x, float* w) {
  const ActivationView v = table.view();
  for (int j = 0; j < v.nTargets; ++j) w[j] = targetWeight(v, x, j);
}

}  // namespace fplay::core
