// review_plan.cpp — seeded trial order, balanced assignment and random poses (review_plan.h).
#include "core/review_plan.h"

#include <string>
#include <utility>

#include "core/error.h"

namespace fplay::core {

std::uint64_t SeededRandom::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t SeededRandom::below(std::uint64_t n) {
  FPLAY_ASSERT(n >= 1, "below(0)");
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n: draws under it would bias the low residues
  for (;;) {
    const std::uint64_t x = next();
    if (x >= threshold) return x % n;
  }
}

double SeededRandom::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

namespace {
template <class T>
void shuffle(std::vector<T>& v, SeededRandom& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}
}  // namespace

std::vector<ReviewTrialPlan> planReviewTrials(int nStimuli, int nTrials, std::uint64_t seed) {
  if (nStimuli < 1) throw InvalidInput("review plan: stimuli: expected >= 1, got " + std::to_string(nStimuli));
  if (nTrials < 1) throw InvalidInput("review plan: trials: expected >= 1, got " + std::to_string(nTrials));
  SeededRandom rng(seed);
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(nTrials));
  std::vector<int> round(static_cast<std::size_t>(nStimuli));
  while (static_cast<int>(order.size()) < nTrials) {
    for (int i = 0; i < nStimuli; ++i) round[i] = i;
    shuffle(round, rng);
    if (!order.empty() && nStimuli > 1 && round.front() == order.back())
      std::swap(round.front(), round[1 + rng.below(static_cast<std::uint64_t>(nStimuli - 1))]);
    for (int s : round)
      if (static_cast<int>(order.size()) < nTrials) order.push_back(s);
  }
  std::vector<char> aFirst(static_cast<std::size_t>(nTrials), 0);
  for (int i = 0; i < nTrials / 2; ++i) aFirst[i] = 1;
  if (nTrials % 2 == 1) aFirst[nTrials - 1] = static_cast<char>(rng.below(2));
  shuffle(aFirst, rng);
  std::vector<ReviewTrialPlan> plan(static_cast<std::size_t>(nTrials));
  for (int i = 0; i < nTrials; ++i) plan[i] = {order[i], aFirst[i] != 0};
  return plan;
}

Eigen::VectorXf seededRandomPose(int nControls, std::uint64_t poseSeed, int k) {
  if (nControls < 0) throw InvalidInput("random pose: controls: expected >= 0, got " + std::to_string(nControls));
  if (k < 0) throw InvalidInput("random pose: index: expected >= 0, got " + std::to_string(k));
  SeededRandom mix(poseSeed);
  SeededRandom rng(mix.next() ^ SeededRandom(static_cast<std::uint64_t>(k)).next());
  Eigen::VectorXf x = Eigen::VectorXf::Zero(nControls);
  for (int c = 0; c < nControls; ++c)
    if (rng.uniform() < 0.3) x[c] = static_cast<float>(1.0 - rng.uniform());
  return x;
}

}  // namespace fplay::core
