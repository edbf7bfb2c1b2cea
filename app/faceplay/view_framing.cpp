// view_framing.cpp — the range box, clip frames, the named views (view_framing.h).
#include "app/faceplay/view_framing.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/faceplay/player_session.h"
#include "core/error.h"
#include "core/rig_eval.h"
#include "core/text.h"

namespace fplay::app {

namespace {
constexpr float kDeg = 3.14159265358979f / 180.0f;
}

void Bounds::add(const Eigen::Vector3f& p) {
  if (!p.allFinite()) return;
  lo = lo.cwiseMin(p);
  hi = hi.cwiseMax(p);
}

void Bounds::add(const core::Positions& points) {
  for (Eigen::Index v = 0; v < points.rows(); ++v) add(Eigen::Vector3f(points.row(v).transpose()));
}

Bounds rangeBounds(const core::Rig& rig) {
  Bounds box;
  box.add(rig.n);
  const Eigen::Index V = rig.n.rows();
  for (Eigen::Index j = 0; j < rig.B.cols(); ++j) {
    Eigen::Vector3f lo = box.lo, hi = box.hi;
    for (Eigen::Index v = 0; v < V; ++v) {
      const Eigen::Vector3f p = rig.n.row(v).transpose() + rig.B.col(j).segment<3>(3 * v);
      if (!p.allFinite()) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    box.lo = lo;
    box.hi = hi;
  }
  if (rig.jaw.present) {
    for (int c : rig.jaw.controls()) {
      if (c < 0 || c >= rig.nControls()) continue;
      Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls());
      x[c] = 1.0f;
      core::Positions p = rig.n;
      core::applyJawLbs(rig.jaw, x, p);
      box.add(p);
    }
  }
  return box;
}

void addClipBounds(Bounds& box, const core::Rig& rig, const core::BlendshapeOperator& M, const core::Clip& clip,
                   double length, const core::SkeletalClip* skeletal) {
  if (clip.nKeys() == 0) return;
  std::vector<int> control(clip.channels.size());
  for (std::size_t k = 0; k < clip.channels.size(); ++k) control[k] = rig.controlIndex(clip.channels[k]);
  std::vector<double> times;
  const int nKeys = clip.nKeys();
  const int keySamples = std::min(nKeys, kClipSamples);  // evenly through the keys, the first and the last included
  for (int s = 0; s < keySamples; ++s)
    times.push_back(clip.times[static_cast<std::size_t>(keySamples == 1 ? 0 : std::lround(double(s) * (nKeys - 1) / (keySamples - 1)))]);
  const double end = std::max(length, clip.endTime());
  for (int s = 0; s <= kClipSamples && end > 0.0; ++s) times.push_back(end * s / kClipSamples);
  const bool skinned = skeletal && rig.skin.present() && !skeletal->tracks.empty();
  Eigen::VectorXf x = Eigen::VectorXf::Zero(rig.nControls()), w;
  core::Positions p;
  core::SkinPose pose;
  for (double t : times) {
    const Eigen::VectorXf values = clip.sample(t);
    x.setZero();
    for (std::size_t k = 0; k < control.size(); ++k)
      if (control[k] >= 0) x[control[k]] = values[Eigen::Index(k)];
    if (!x.allFinite()) continue;
    if (skinned) pose = core::sampleSkinPose(rig.skin, *skeletal, t);
    core::activate(rig.rules, x, w);
    core::evaluatePositions(rig, M, x, w, p, nullptr, skinned ? &pose : nullptr);
    box.add(p);
  }
}

Bounds viewBounds(PlayerSession& session, bool frameAll) {
  Bounds box = rangeBounds(session.rig());
  const TimelineClip* clip = session.timelineClip();
  if (frameAll && clip)
    addClipBounds(box, session.rig(), session.representations().dense(), clip->baked(), clip->length, &clip->skeletal);
  return box;
}

CameraView parseCameraView(const std::string& text) {
  CameraView v;
  const std::string t = core::toLower(text);
  if (t == "front") {
    v.kind = CameraView::Kind::Front;
  } else if (t == "side") {
    v.kind = CameraView::Kind::Side;
    v.azimuthDeg = 90.0f;
  } else if (t == "three-quarter" || t == "threequarter" || t == "3/4") {
    v.kind = CameraView::Kind::ThreeQuarter;
    v.azimuthDeg = 35.0f;
    v.elevationDeg = 12.0f;
  } else {
    float n[3];
    std::string rest = text;
    for (int k = 0; k < 3; ++k) {
      const std::size_t comma = rest.find(',');
      if ((k < 2) != (comma != std::string::npos))
        throw InvalidInput("--camera " + core::quoted(text) +
                                 ": expected front, side, three-quarter or AZ,EL,DIST (degrees, degrees, mesh units)");
      const std::string field = k < 2 ? rest.substr(0, comma) : rest;
      if (k < 2) rest = rest.substr(comma + 1);
      const char* names[3] = {"azimuth", "elevation", "distance"};
      try {
        std::size_t used = 0;
        n[k] = std::stof(field, &used);
        if (used != field.size()) throw std::invalid_argument(field);
      } catch (const std::exception&) {
        throw InvalidInput("--camera " + core::quoted(text) + ": " + names[k] + " " + core::quoted(field) +
                                 " is not a number");
      }
      if (!std::isfinite(n[k]))
        throw InvalidInput("--camera " + core::quoted(text) + ": " + names[k] + " is " + core::describe(n[k]));
    }
    if (std::fabs(n[1]) > 89.0f)
      throw InvalidInput("--camera " + core::quoted(text) + ": elevation " + core::describe(n[1]) +
                               " is outside [-89, 89] degrees");
    if (!(n[2] > 0.0f))
      throw InvalidInput("--camera " + core::quoted(text) + ": distance " + core::describe(n[2]) +
                               " must be > 0 (mesh units)");
    v.kind = CameraView::Kind::Custom;
    v.azimuthDeg = n[0];
    v.elevationDeg = n[1];
    v.distance = n[2];
  }
  return v;
}

std::string cameraViewName(const CameraView& v) {
  switch (v.kind) {
    case CameraView::Kind::Default: return "default";
    case CameraView::Kind::Front: return "front";
    case CameraView::Kind::Side: return "side";
    case CameraView::Kind::ThreeQuarter: return "three-quarter";
    case CameraView::Kind::Custom: break;
  }
  return core::describe(v.azimuthDeg) + "," + core::describe(v.elevationDeg) + "," + core::describe(v.distance);
}

void applyView(render::OrbitCamera& camera, const CameraView& view, const Bounds& box) {
  Eigen::Vector3f lo = box.lo, hi = box.hi;
  if (box.empty()) {
    lo = Eigen::Vector3f::Constant(-0.5f);
    hi = Eigen::Vector3f::Constant(0.5f);
  }
  camera.frame(lo, hi);  // target, radius, fitted distance; front
  float az = view.azimuthDeg, el = view.elevationDeg;
  if (view.kind == CameraView::Kind::Default) {
    const Eigen::Vector3f e = hi - lo;
    const float flat = 1e-3f * std::max(e.norm(), 1e-12f);
    if (e.x() <= flat || e.y() <= flat) {  // the front view would see it edge-on
      az = 35.0f;
      el = 30.0f;
    }
  }
  camera.yaw = az * kDeg;
  camera.pitch = std::clamp(el, -89.0f, 89.0f) * kDeg;
  if (view.kind == CameraView::Kind::Custom) camera.distance = view.distance;
}

}  // namespace fplay::app
