// clip.h — an animation clip: named channels (rig controls x) sampled over time.
// Sources: glTF `weights` animations (LINEAR / STEP / CUBICSPLINE samplers) and Live Link Face CSV captures.
// Sampling follows glTF 2.0 §3.11 (Animations): times strictly increasing, before the first key the first value
// holds, after the last key the last value holds; CUBICSPLINE uses Hermite with (t_{k+1}-t_k)-scaled tangents.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/enum_names.h"

namespace fplay::core {

enum class Interpolation { Step, Linear, CubicSpline };

/// glTF 2.0's sampler interpolation names (§3.11), also used in messages.
inline constexpr EnumName<Interpolation> kInterpolationNames[] = {{Interpolation::Linear, "LINEAR"},
                                                                  {Interpolation::Step, "STEP"},
                                                                  {Interpolation::CubicSpline, "CUBICSPLINE"}};

struct Clip {
  std::string name;
  std::vector<std::string> channels;  ///< C channel names; each names a rig control (primary)
  std::vector<double> times;          ///< K key times in seconds, strictly increasing
  Eigen::MatrixXf values;             ///< K x C key values
  Eigen::MatrixXf inTangents;         ///< K x C (CubicSpline only, else empty)
  Eigen::MatrixXf outTangents;        ///< K x C (CubicSpline only, else empty)
  Interpolation interpolation = Interpolation::Linear;

  int nKeys() const { return static_cast<int>(times.size()); }
  int nChannels() const { return static_cast<int>(channels.size()); }
  double startTime() const { return times.empty() ? 0.0 : times.front(); }
  double endTime() const { return times.empty() ? 0.0 : times.back(); }
  double duration() const { return endTime() - startTime(); }

  /// Channel values at time t (C values). O(log K + C).
  Eigen::VectorXf sample(double t) const;

  /// Throws InvalidInput naming `where` and the offending key/channel when sizes, ordering or finiteness fail.
  void validate(const std::string& where) const;
};

}  // namespace fplay::core
