// mesh_quantity.cpp — the list of the mesh's quantities and the one-shown-at-a-time rule (mesh_quantity.h).
#include "app/faceplay/mesh_quantity.h"

#include "app/faceplay/error_heatmap.h"
#include "app/faceplay/influence_region.h"

namespace fplay::app {

MeshQuantities::MeshQuantities() {
  add(std::make_unique<ErrorHeatmap>());
  add(std::make_unique<InfluenceRegion>());
}

MeshQuantity& MeshQuantities::add(std::unique_ptr<MeshQuantity> q) {
  list_.push_back(std::move(q));
  return *list_.back();
}

MeshQuantity* MeshQuantities::find(const std::string& key) {
  for (auto& q : list_)
    if (key == q->key()) return q.get();
  return nullptr;
}

MeshQuantity* MeshQuantities::withShortcut(int key) {
  for (auto& q : list_)
    if (q->shortcut() != 0 && key == q->shortcut()) return q.get();
  return nullptr;
}

std::vector<std::string> MeshQuantities::keys() const {
  std::vector<std::string> k;
  for (const auto& q : list_) k.emplace_back(q->key());
  return k;
}

void MeshQuantities::show(MeshQuantity& q, bool on) {
  if (on)
    for (auto& other : list_) other->shown_ = false;
  q.shown_ = on;
}

const MeshQuantity* MeshQuantities::shown() const {
  for (const auto& q : list_)
    if (q->shown()) return q.get();
  return nullptr;
}

void MeshQuantities::setRig(const core::Rig& rig) {
  for (auto& q : list_) q->setRig(rig);
}

void MeshQuantities::configure(FrameEvaluator& evaluator) const {
  for (const auto& q : list_) q->configure(evaluator);
}

void MeshQuantities::update(const FrameEvaluator& evaluator, render::VertexSink& mesh) {
  for (auto& q : list_)
    if (q->shown()) q->update(evaluator, mesh);
}

void MeshQuantities::style(render::DrawOptions& options) const {
  if (const MeshQuantity* q = shown()) q->style(options);
}

void MeshQuantities::drawUi(const AppContext& c) {
  for (auto& q : list_)
    if (q->shown()) q->drawUi(c);
}

}  // namespace fplay::app
