// activation_table.h — the secondary activation w = f(x) (rig_rules.h) and the jaw transform T(x) (jaw.h) compiled
// into flat arrays, the per-frame form the GPU reads (gpu/activation_gpu.h): with it the device computes the whole
// frame from x, and the host uploads x and nothing else (issue 11, docs/gpu.md "Whole frame").
//
//   target j   Primary(c)        w_j = x_c
//              InBetween(c, w0)  w_j = (x_c − a)/(w0 − a) on [a, w0], (b − x_c)/(b − w0) on (w0, b], else 0, with
//                                a < w0 < b the neighbouring keys of control c (0 and 1 at the ends), resolved here
//              Corrective(d_i)   w_j = Π_i w_{d_i}, each driver's weight computed from its own (Primary or
//                                InBetween) rule, so every target is independent: one thread per target, no passes
//   jaw        (open, side, fwd) = (x[openControl], x[leftControl] − x[rightControl], x[forwardControl])
//              T(x) = Translate(fwd·d·forwardDir) · Rot(pivot, sideAxis, side·α_s) · Rot(pivot, openAxis, open·α_o)
//              as [L | t]: T p = L p + t, L row-major
//
// The evaluation functions are FPLAY_HOST_DEVICE inline (host_device.h): the CPU and the device run the same
// float operations in the same order. They are tested against the references core::activate (bit-identical: the
// same formulas and operation order) and core::jawTransform (Eigen; equal to float rounding).
// Cost per frame: O(T + Σ|drivers|) with no allocation; the table holds 24T + 4·Σ|drivers| bytes.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/host_device.h"
#include "core/rig.h"

namespace fplay::core {

/// The jaw of JawRig as plain numbers (axes normalized once here, as jawTransform normalizes them).
struct JawTable {
  int present = 0;
  float pivot[3] = {0, 0, 0};
  float openAxis[3] = {1, 0, 0}, sideAxis[3] = {0, 1, 0}, forwardDir[3] = {0, 0, 1};
  float openAngle = 0, sideAngle = 0, forwardDistance = 0;
  int openControl = -1, leftControl = -1, rightControl = -1, forwardControl = -1;
};

/// [L | t] of T(x). identity: L = I and t = 0 exactly (the CPU then skips the LBS, and so does the device).
struct JawAffineF {
  float L[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float t[3] = {0, 0, 0};
  int identity = 1;
};

enum class ActivationKind : std::int32_t { Primary = 0, InBetween = 1, Corrective = 2 };

/// Pointers into an activation table (host vectors, or their device copies). All arrays have nTargets entries
/// except driverBegin (nTargets + 1) and drivers (driverBegin[nTargets]).
struct ActivationView {
  int nControls = 0, nTargets = 0;
  const std::int32_t* kind = nullptr;
  const std::int32_t* control = nullptr;
  const float* a = nullptr;
  const float* w0 = nullptr;
  const float* b = nullptr;
  const std::int32_t* driverBegin = nullptr;
  const std::int32_t* drivers = nullptr;
};

/// Owns the arrays of an ActivationView.
struct ActivationTable {
  int nControls = 0, nTargets = 0;
  std::vector<std::int32_t> kind, control, driverBegin, drivers;
  std::vector<float> a, w0, b;
  JawTable jaw;
  ActivationView view() const;
};

/// Compiles rules (validated: validateRules) and the jaw. Throws InvalidInput for rules that activate() rejects
/// (control or driver index out of range, a corrective driving a corrective).
ActivationTable compileActivation(const RigRules& rules, const JawRig& jaw);

// [SECTION] evaluation (host and device)

/// The in-between hat of the formula above at x (finite), in the caller's precision: float here and on the device,
/// double in direct manipulation's solver (activation_plan.h). The one copy of the hat's branches.
template <class S>
FPLAY_HOST_DEVICE inline S hatWeight(S x, S a, S w0, S b) {
  if (x >= a && x <= w0) return (x - a) / (w0 - a);
  if (x > w0 && x <= b) return (b - x) / (b - w0);
  return S(0);
}

/// w_j of a Primary or InBetween target j.
FPLAY_HOST_DEVICE inline float directWeight(const ActivationView& t, const float* x, int j) {
  const float xc = x[t.control[j]];
  if (t.kind[j] == static_cast<std::int32_t>(ActivationKind::Primary)) return xc;
  return hatWeight(xc, t.a[j], t.w0[j], t.b[j]);
}

/// w_j = f(x)_j for any target j.
FPLAY_HOST_DEVICE inline float targetWeight(const ActivationView& t, const float* x, int j) {
  if (t.kind[j] != static_cast<std::int32_t>(ActivationKind::Corrective)) return directWeight(t, x, j);
  float p = 1.0f;
  for (int i = t.driverBegin[j]; i < t.driverBegin[j + 1]; ++i) p *= directWeight(t, x, t.drivers[i]);
  return p;
}

/// x[c] for a control index, 0 for an absent one (-1).
FPLAY_HOST_DEVICE inline float jawControl(const float* x, int c) { return c < 0 ? 0.0f : x[c]; }

/// R(axis, θ) as Eigen's AngleAxis::toRotationMatrix writes it (row-major into R).
FPLAY_HOST_DEVICE inline void axisAngle(const float axis[3], float angle, float R[9]) {
  const float s = sinf(angle), c = cosf(angle);
  const float sa[3] = {s * axis[0], s * axis[1], s * axis[2]};
  const float ca[3] = {(1.0f - c) * axis[0], (1.0f - c) * axis[1], (1.0f - c) * axis[2]};
  float tmp = ca[0] * axis[1];
  R[1] = tmp - sa[2];
  R[3] = tmp + sa[2];
  tmp = ca[0] * axis[2];
  R[2] = tmp + sa[1];
  R[6] = tmp - sa[1];
  tmp = ca[1] * axis[2];
  R[5] = tmp - sa[0];
  R[7] = tmp + sa[0];
  R[0] = ca[0] * axis[0] + c;
  R[4] = ca[1] * axis[1] + c;
  R[8] = ca[2] * axis[2] + c;
}

/// T(x) of the table's jaw (formula above). Absent jaw: identity.
FPLAY_HOST_DEVICE inline JawAffineF jawAffine(const JawTable& j, const float* x) {
  JawAffineF T;
  if (!j.present) return T;
  const float open = jawControl(x, j.openControl);
  const float side = jawControl(x, j.leftControl) - jawControl(x, j.rightControl);
  const float fwd = jawControl(x, j.forwardControl);
  float Ro[9], Rs[9];
  axisAngle(j.openAxis, open * j.openAngle, Ro);
  axisAngle(j.sideAxis, side * j.sideAngle, Rs);
  // Rot(pivot, R) = [R | pivot − R pivot];  T = Translate(f) · [Rs | ts] · [Ro | to] = [Rs Ro | Rs to + ts + f]
  float to[3], ts[3];
  for (int r = 0; r < 3; ++r) {
    to[r] = j.pivot[r] - (Ro[3 * r] * j.pivot[0] + Ro[3 * r + 1] * j.pivot[1] + Ro[3 * r + 2] * j.pivot[2]);
    ts[r] = j.pivot[r] - (Rs[3 * r] * j.pivot[0] + Rs[3 * r + 1] * j.pivot[1] + Rs[3 * r + 2] * j.pivot[2]);
  }
  const float fd = fwd * j.forwardDistance;
  bool identity = true;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const float v = Rs[3 * r] * Ro[c] + Rs[3 * r + 1] * Ro[3 + c] + Rs[3 * r + 2] * Ro[6 + c];
      T.L[3 * r + c] = v;
      identity = identity && v == (r == c ? 1.0f : 0.0f);
    }
    T.t[r] = (Rs[3 * r] * to[0] + Rs[3 * r + 1] * to[1] + Rs[3 * r + 2] * to[2]) + ts[r] + fd * j.forwardDir[r];
    identity = identity && T.t[r] == 0.0f;
  }
  T.identity = identity ? 1 : 0;
  return T;
}

/// w = f(x) on the CPU through the table: w has nTargets entries, x nControls (finite: the caller checks, as
/// core::activate does).
void activate(const ActivationTable& table, const float* x, float* w);

}  // namespace fplay::core
