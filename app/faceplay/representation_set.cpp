// representation_set.cpp — lazy construction of each representation.
#include "app/faceplay/representation_set.h"

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/operator_registry.h"
#include "core/text.h"

namespace fplay::app {

RepresentationSet::RepresentationSet(std::shared_ptr<const core::Rig> rig) : rig_(std::move(rig)) {
  slot(core::Representation::Dense).op =
      core::makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf>(rig_, &rig_->B));
}

void RepresentationSet::install(core::Representation r, std::shared_ptr<const core::HssMatrix> H,
                                const std::string& blobPath) {
  auto op = core::makeOperator(r, *rig_, H.get());  // checks size and banded-ness against r
  Slot& s = slot(r);
  s.op.reset();  // before the matrix it wraps
  s.H = std::move(H);
  s.op = std::move(op);
  s.blobPath = blobPath;
}

void RepresentationSet::attachBlob(const std::string& path) {
  auto blob = std::make_shared<core::HssBlob>(core::loadHssBlobFor(path, *rig_));
  const core::Representation r = core::hssRepresentation(blob->options.banded != core::BandedMode::None);
  install(r, std::shared_ptr<const core::HssMatrix>(blob, &blob->H), path);
  blobPath_ = path;
}

std::string RepresentationSet::origin(core::Representation r) const {
  if (!core::traits(r).isHss) return "";
  const Slot& s = slot(r);
  if (!s.blobPath.empty()) return "blob " + s.blobPath;
  return built(r) ? "built in-process (default options)" : "built on first use";
}

core::HssOptions RepresentationSet::defaultHssOptions(core::Representation r) {
  const core::RepresentationTraits& t = core::traits(r);
  if (!t.isHss)
    throw InvalidInput("HSS representation: expected \"hss\" or \"hss-banded\", got " + core::quoted(t.name));
  core::HssOptions o;
  o.banded = t.banded ? core::BandedMode::All : core::BandedMode::None;
  return o;
}

void RepresentationSet::adopt(core::Representation r, std::shared_ptr<const core::HssMatrix> H) {
  defaultHssOptions(r);  // validates r
  if (!H) throw InvalidInput(std::string("adopt ") + core::representationName(r) + ": no HSS matrix");
  install(r, std::move(H), "");
}

const core::BlendshapeOperator& RepresentationSet::get(core::Representation r, const core::Progress& progress) {
  Slot& s = slot(r);
  if (s.op) return *s.op;
  if (core::traits(r).isHss)
    install(r, std::make_shared<const core::HssMatrix>(core::buildHss(rig_->B, defaultHssOptions(r), progress)), "");
  else
    s.op = core::makeOperator(r, *rig_);
  return *s.op;
}

}  // namespace fplay::app
