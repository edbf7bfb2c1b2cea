// control_values.h — the check every evaluation of x runs first: x holds the rig's C control values (rig_rules.h),
// all finite. Shared by core::activate (rig_rules.cpp) and the device pipeline (gpu/frame_pipeline.cpp), which
// must refuse the same x with the same words before it uploads it.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/rig_rules.h"
#include "core/text.h"

namespace fplay::core {

/// Throws InvalidInput "<where>: x: expected C control values, got n" or "<where>: control c '<name>': expected a
/// finite value, got v". Cost O(C).
inline void requireControlValues(const RigRules& rules, const Eigen::VectorXf& x, const std::string& where) {
  const int C = rules.nControls();
  if (x.size() != C)
    throw InvalidInput(where + ": x: expected " + std::to_string(C) + " control values, got " + std::to_string(x.size()));
  for (int c = 0; c < C; ++c)
    if (!std::isfinite(x[c]))
      throw InvalidInput(where + ": control " + std::to_string(c) + " '" + rules.controls[c] +
                         "': expected a finite value, got " + describe(x[c]));
}

}  // namespace fplay::core
