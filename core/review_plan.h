// review_plan.h — what a blind A/B review shows, in which order and on which side, all from one seed
// (docs/review.md). Reproducible across machines and compilers: the generator is SplitMix64 (Steele et al. 2014)
// with rejection-sampled bounded integers and our own Fisher–Yates shuffle, not std::shuffle or std::*_distribution
// (whose algorithms the C++ standard leaves to the library).
//
//   order       the stimuli 0..S-1 in a fresh random permutation per round, rounds concatenated until N trials
//               (every stimulus is shown once before any is repeated; a round never starts with the stimulus the
//               previous one ended on when S > 1)
//   assignment  aFirst (A on the left / shown first) for exactly floor(N/2) trials and B first for floor(N/2); when
//               N is odd the remaining trial's side is a coin flip; the sides are then shuffled over the trials
//   random pose control c of pose k is on with probability 0.3, then uniform in (0, 1] (the distribution of
//               report.h's random poses), drawn from its own stream (poseSeed, k): pose k does not depend on N or the session seed,
//               so every reviewer of "random:1" judges the same poses, in their own order
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace fplay::core {

struct ReviewTrialPlan {
  int stimulus = 0;   ///< index into the session's stimuli
  bool aFirst = true; ///< A is the left / first view
};

/// nTrials trials over nStimuli stimuli, in presentation order. nStimuli >= 1, nTrials >= 1, else InvalidInput.
/// Cost O(nTrials).
std::vector<ReviewTrialPlan> planReviewTrials(int nStimuli, int nTrials, std::uint64_t seed);

/// Random pose k (>= 0) of the pose set `poseSeed`: nControls values in [0, 1].
Eigen::VectorXf seededRandomPose(int nControls, std::uint64_t poseSeed, int k);

/// A seeded generator: SplitMix64 with unbiased bounded draws.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in [0, n), n >= 1 (rejection sampling: no modulo bias).
  std::uint64_t below(std::uint64_t n);
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();

 private:
  std::uint64_t state_;
};

}  // namespace fplay::core
