// representation_set.cpp — lazy construction of each representation.
#include "app/faceplay/representation_set.h"

#include <algorithm>
#include <cstdio>

#include "core/format_number.h"
#include "core/baseline_tuning.h"
#include "core/dense_operator.h"
#include "core/error.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/mesh_unit.h"
#include "core/operator_registry.h"
#include "core/report.h"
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
  blobBudget_ = blob->budget;
}

std::string RepresentationSet::origin(core::Representation r) const {
  const Slot& s = slot(r);
  if (!core::traits(r).isHss) return s.note;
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

namespace fplay::app {

namespace {
std::string fmt(const char* f, double v) { return core::formatNumber(f, v); }
/// Errors against B from T applies on unit vectors (report.h), no random poses and one frame per clip.
core::ErrorReport measuredErrors(const core::Rig& rig, const core::BlendshapeOperator& op) {
  core::ErrorOptions eo;
  eo.clipFrames = 1;
  eo.randomPoses = 0;
  return core::compareToDense(rig, op, eo);
}
}  // namespace

const core::RepresentationChoice& RepresentationSet::chooseAutomatically(const AutoChoiceOptions& o) {
  const core::Rig& rig = *rig_;
  const core::ReportUnit unit = core::reportUnit(rig.name, o.meshUnit);
  const double lengthScale = unit.perMeshUnit;
  const core::ChoiceBudget budget =
      blobBudget_ ? core::recordedChoiceBudget(*blobBudget_, blobPath_) : core::defaultChoiceBudget(unit);
  const double denseBytes = static_cast<double>(dense().storageBytes());
  std::vector<core::ChoiceCandidate> cands;
  std::vector<const core::BlendshapeOperator*> ops;  // parallel to cands (null: excluded)
  std::unique_ptr<core::BlendshapeOperator> tuned[2];  // vblock-fp16, vblock
  auto add = [&](core::ChoiceCandidate c, const core::BlendshapeOperator* op) {
    cands.push_back(std::move(c));
    ops.push_back(cands.back().excluded.empty() ? op : nullptr);
  };
  {
    core::ChoiceCandidate c;
    c.representation = core::Representation::Dense;
    c.label = "dense";
    c.storageBytes = dense().storageBytes();
    c.errorSource = "exact";
    add(c, &dense());
  }
  for (const core::Representation r : {core::Representation::Hss, core::Representation::HssBanded}) {
    const Slot& s = slot(r);
    if (!s.op) continue;
    core::ChoiceCandidate c;
    c.representation = r;
    c.label = std::string(core::representationName(r)) + (s.blobPath.empty() ? " (built in-process)" : " (blob " + s.blobPath + ")");
    c.storageBytes = s.op->storageBytes();
    if (!s.blobPath.empty() && s.blobPath == blobPath_ && blobBudget_) {
      c.relativeError = blobBudget_->metRelativeError;
      c.maxVertexError = blobBudget_->metMaxVertexError;
      c.errorSource = "recorded by facepack compress";
    } else {
      const double oneApplyS = core::medianApplyMs(*s.op, 1) * 1e-3;
      const double cost = oneApplyS * static_cast<double>(rig.nTargets());
      if (cost <= o.errorSeconds) {
        const core::ErrorReport e = measuredErrors(rig, *s.op);
        c.relativeError = e.relativeError;
        c.maxVertexError = e.maxVertexError;
        c.errorSource = "measured";
      } else {
        c.excluded = "errors not recorded (compress with --rel-error / --max-error-mm) and measuring them (T = " +
                     std::to_string(rig.nTargets()) + " applies, ~" + fmt("%.1f", cost) + " s) exceeds " +
                     fmt("%.1f", o.errorSeconds) + " s at startup";
      }
    }
    add(c, s.op.get());
  }
  if (!o.cudaDevice) {
    const double target = budget.relativeError > 0 ? 0.98 * budget.relativeError : core::kDefaultRelativeError;
    const core::Representation baselines[2] = {core::Representation::VBlockFp16, core::Representation::VBlock};
    for (int i = 0; i < 2; ++i) {
      core::ChoiceCandidate c;
      c.representation = baselines[i];
      try {
        core::TunedBaseline b = core::tuneToRelativeError(baselines[i], rig, target, 0.02);
        const core::ErrorReport e = measuredErrors(rig, *b.op);
        c.label = std::string(core::representationName(baselines[i])) + " (drop threshold " + fmt("%.3g", b.parameter) +
                  ", tuned to relative error " + fmt("%.3g", target) + ")";
        c.storageBytes = b.op->storageBytes();
        c.relativeError = e.relativeError;
        c.maxVertexError = e.maxVertexError;
        c.errorSource = "measured";
        tuned[i] = std::move(b.op);
      } catch (const InvalidInput& e) {  // B = 0: nothing to tune
        c.label = core::representationName(baselines[i]);
        c.excluded = e.what();
      }
      add(c, tuned[i].get());
    }
  }
  // time the admissible ones, within about o.timingSeconds together
  std::vector<std::size_t> admissible;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (ops[i] && budget.admits(cands[i].relativeError, cands[i].maxVertexError)) admissible.push_back(i);
  const double perCandidateMs = 1e3 * o.timingSeconds / static_cast<double>(std::max<std::size_t>(admissible.size(), 1));
  for (std::size_t i : admissible) {
    const double once = std::max(core::medianApplyMs(*ops[i], 1), 1e-6);
    const int runs = static_cast<int>(std::clamp(perCandidateMs / once - 3.0, 1.0, 15.0));
    cands[i].matvecMs = core::medianApplyMs(*ops[i], runs);
  }
  core::RepresentationChoice choice =
      core::chooseRepresentation(std::move(cands), budget, denseBytes, lengthScale, unit.name);
  if (o.cudaDevice) choice.reason += "; device CUDA: only " + core::cudaRepresentationNames() + " (timed on the CPU)";
  if (choice.chosen >= 0) {  // install the chosen baseline as its representation
    const core::ChoiceCandidate& c = choice.choice();
    for (int i = 0; i < 2; ++i)
      if (tuned[i] && c.representation == (i == 0 ? core::Representation::VBlockFp16 : core::Representation::VBlock)) {
        Slot& s = slot(c.representation);
        s.op = std::move(tuned[i]);
        s.note = "--repr auto: " + c.label;
      }
  }
  autoChoice_ = std::move(choice);
  autoLengthScale_ = lengthScale;
  autoUnitName_ = unit.name;
  return *autoChoice_;
}

}  // namespace fplay::app
