// handle_model.cpp — o_h(x) = LBS_jaw(n_h + B̄ f(x)) for handle vertices (handle_model.h).
#include "core/handle_model.h"

#include <string>

#include "core/error.h"

namespace fplay::core {

Eigen::Affine3d jawAffine(const JawRig& jaw, const Eigen::VectorXd& x) {
  if (!jaw.present) return Eigen::Affine3d::Identity();
  const Eigen::VectorXf xf = x.cast<float>();
  return jawTransform(jaw, jawParameters(jaw, xf)).cast<double>();
}

HandleModel::HandleModel(const Rig& rig, const BlendshapeOperator& M, std::vector<int> vertices)
    : rig_(&rig), vertices_(std::move(vertices)) {
  const int V = rig.nVertices(), T = rig.nTargets();
  if (M.nRows() != 3 * static_cast<Eigen::Index>(V) || M.nCols() != T)
    throw InvalidInput("HandleModel: operator '" + M.name() + "': expected " + std::to_string(3 * V) + " x " +
                       std::to_string(T) + " (3V x T of rig '" + rig.name + "'), got " + std::to_string(M.nRows()) +
                       " x " + std::to_string(M.nCols()));
  if (rig.rules.nTargets() != T)
    throw InvalidInput("HandleModel: rig '" + rig.name + "': expected " + std::to_string(T) + " target rules, got " +
                       std::to_string(rig.rules.nTargets()));
  for (int v : vertices_)
    if (v < 0 || v >= V)
      throw InvalidInput("HandleModel: handle vertex: expected 0.." + std::to_string(V - 1) + ", got " +
                         std::to_string(v));
  const int k = nHandles();
  neutral_.resize(3 * k);
  skin_ = Eigen::VectorXd::Zero(k);
  for (int i = 0; i < k; ++i) {
    const int v = vertices_[static_cast<std::size_t>(i)];
    neutral_.segment<3>(3 * i) = rig.n.row(v).transpose().cast<double>();
    if (rig.jaw.present && rig.jaw.skinWeights.size() == V) skin_[i] = rig.jaw.skinWeights[v];
  }
  const Eigen::MatrixXf R = k > 0 ? M.vertexRows(vertices_) : Eigen::MatrixXf(0, T);
  if (R.rows() != 3 * k || R.cols() != T)
    throw AssertionError("HandleModel: vertexRows of '" + M.name() + "' returned " + std::to_string(R.rows()) + " x " +
                         std::to_string(R.cols()));
  for (int j = 0; j < T; ++j)
    if (!R.col(j).isZero(0.0f)) columns_.push_back(j);
  rows_.resize(3 * k, static_cast<Eigen::Index>(columns_.size()));
  for (std::size_t c = 0; c < columns_.size(); ++c) rows_.col(static_cast<Eigen::Index>(c)) = R.col(columns_[c]).cast<double>();
  plan_ = ActivationPlan(rig.rules, columns_);
}

Eigen::VectorXd HandleModel::blended(const Eigen::VectorXd& x) const {
  return neutral_ + rows_ * plan_.evaluate(x);
}

Eigen::VectorXd HandleModel::skin(const Eigen::VectorXd& p, const Eigen::Affine3d& T) const {
  Eigen::VectorXd o = p;
  for (int i = 0; i < nHandles(); ++i) {
    if (skin_[i] == 0.0) continue;
    const Eigen::Vector3d pi = p.segment<3>(3 * i);
    o.segment<3>(3 * i) = pi + skin_[i] * (T * pi - pi);
  }
  return o;
}

Eigen::VectorXd HandleModel::positions(const Eigen::VectorXd& x) const {
  if (!rig_) throw InvalidInput("HandleModel::positions: the model is empty (default-constructed)");
  if (x.size() != rig_->nControls())
    throw InvalidInput("HandleModel::positions: x: expected " + std::to_string(rig_->nControls()) +
                       " control values, got " + std::to_string(x.size()));
  return skin(blended(x), jawAffine(rig_->jaw, x));
}

Eigen::VectorXd HandleModel::Split::offset(const Eigen::VectorXd& x) const {
  Eigen::VectorXd w(constPlan.nTargets());
  constPlan.evaluate(x.data(), w.data());
  return neutral + constRows * w;
}

HandleModel::Split HandleModel::split(const std::vector<char>& free) const {
  if (!rig_) throw InvalidInput("HandleModel::split: the model is empty (default-constructed)");
  if (static_cast<int>(free.size()) != rig_->nControls())
    throw InvalidInput("HandleModel::split: free: expected " + std::to_string(rig_->nControls()) +
                       " flags (one per control), got " + std::to_string(free.size()));
  std::vector<int> varT, constT, varC, constC;
  for (int k = 0; k < plan_.nTargets(); ++k) {
    bool dep = false;
    for (const ActivationPlan::Factor* f = plan_.factorsBegin(k); f != plan_.factorsEnd(k) && !dep; ++f)
      dep = free[static_cast<std::size_t>(f->control)] != 0;
    (dep ? varT : constT).push_back(columns_[static_cast<std::size_t>(k)]);
    (dep ? varC : constC).push_back(k);
  }
  Split s;
  s.varPlan = ActivationPlan(rig_->rules, varT);
  s.constPlan = ActivationPlan(rig_->rules, constT);
  s.varRows.resize(rows_.rows(), static_cast<Eigen::Index>(varC.size()));
  for (std::size_t c = 0; c < varC.size(); ++c) s.varRows.col(static_cast<Eigen::Index>(c)) = rows_.col(varC[c]);
  s.constRows.resize(rows_.rows(), static_cast<Eigen::Index>(constC.size()));
  for (std::size_t c = 0; c < constC.size(); ++c) s.constRows.col(static_cast<Eigen::Index>(c)) = rows_.col(constC[c]);
  s.neutral = neutral_;
  return s;
}

}  // namespace fplay::core
