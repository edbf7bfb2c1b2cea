// representation_set.cpp — lazy construction of each representation.
#include "app/faceplay/representation_set.h"

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/operator_registry.h"

namespace fplay::app {

RepresentationSet::RepresentationSet(std::shared_ptr<const core::Rig> rig) : rig_(std::move(rig)) {
  ops_["dense"] = core::makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf>(rig_, &rig_->B));
}

RepresentationSet::~RepresentationSet() {
  ops_.clear();  // HSS operators share their generators with blobs_ / builtHss_: destroy them first
}

void RepresentationSet::attachBlob(const std::string& path) {
  auto blob = std::make_shared<core::HssBlob>(core::loadHssBlobFor(path, *rig_));
  const std::string name = blob->options.banded == core::BandedMode::None ? "hss" : "hss-banded";
  auto op = core::makeOperator(name, *rig_, &blob->H);
  ops_.erase(name);
  blobs_[name] = Attached{std::move(blob), path};
  builtHss_[name == "hss" ? 0 : 1].reset();
  ops_[name] = std::move(op);
  blobPath_ = path;
}

std::vector<std::string> RepresentationSet::names() const { return core::representationNames(); }

std::string RepresentationSet::origin(const std::string& name) const {
  if (name != "hss" && name != "hss-banded") return "";
  const auto b = blobs_.find(name);
  if (b != blobs_.end()) return "blob " + b->second.path;
  return built(name) ? "built in-process (default options)" : "built on first use";
}

const core::HssMatrix* RepresentationSet::hssMatrix(const std::string& name) const {
  if (name != "hss" && name != "hss-banded") return nullptr;
  const auto b = blobs_.find(name);
  if (b != blobs_.end()) return &b->second.blob->H;
  return static_cast<const core::HssMatrix*>(builtHss_[name == "hss" ? 0 : 1].get());
}

core::HssOptions RepresentationSet::defaultHssOptions(const std::string& name) {
  if (name != "hss" && name != "hss-banded")
    throw InvalidInput("HSS representation: expected \"hss\" or \"hss-banded\", got \"" + name + "\"");
  core::HssOptions o;
  o.banded = name == "hss" ? core::BandedMode::None : core::BandedMode::All;
  return o;
}

void RepresentationSet::adopt(const std::string& name, std::shared_ptr<core::HssMatrix> H) {
  defaultHssOptions(name);  // validates the name
  if (!H) throw InvalidInput("adopt " + name + ": no HSS matrix");
  auto op = core::makeOperator(name, *rig_, H.get());  // checks size and banded-ness against the name
  ops_.erase(name);
  blobs_.erase(name);
  builtHss_[name == "hss" ? 0 : 1] = std::move(H);
  ops_[name] = std::move(op);
}

const core::BlendshapeOperator& RepresentationSet::get(const std::string& name, const core::Progress& progress) {
  auto it = ops_.find(name);
  if (it != ops_.end()) return *it->second;
  std::unique_ptr<core::BlendshapeOperator> op;
  if (name == "hss" || name == "hss-banded") {
    auto H = std::make_shared<core::HssMatrix>(core::buildHss(rig_->B, defaultHssOptions(name), progress));
    op = core::makeOperator(name, *rig_, H.get());
    builtHss_[name == "hss" ? 0 : 1] = H;
  } else {
    op = core::makeOperator(name, *rig_);  // unknown names: InvalidInput listing the valid names
  }
  auto& ref = *op;
  ops_[name] = std::move(op);
  return ref;
}

}  // namespace fplay::app
