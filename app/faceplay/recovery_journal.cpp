// recovery_journal.cpp — the unsaved work ↔ JSON, and when to write it (recovery_journal.h).
#include "app/faceplay/recovery_journal.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

#include "app/faceplay/clip_edit.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_guard.h"
#include "core/text.h"

namespace fplay::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json vectorJson(const Eigen::VectorXf& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

/// The field `key` of object j, checked to exist (else FileError naming where.key).
const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw FileError(where + ": \"" + key + "\": expected a value, got nothing");
  return j[key];
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw FileError(where + ": \"" + key + "\": expected a finite number, got " + v.dump());
  return v.get<double>();
}

/// An integer field of [lo, hi] (range-checked: a journal's 1e300 is refused, never cast).
int integer(const json& j, const char* key, const std::string& where, int lo, int hi) {
  const double v = number(j, key, where);
  const std::optional<long long> i = core::integralValue(v, lo, hi);
  if (!i)
    throw FileError(where + ": \"" + key + "\": expected an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got " + field(j, key, where).dump());
  return static_cast<int>(*i);
}

Eigen::VectorXf floats(const json& a, Eigen::Index n, const std::string& where) {
  if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != n)
    throw FileError(where + ": expected an array of " + std::to_string(n) + " numbers, got " +
                    (a.is_array() ? std::to_string(a.size()) + " values" : std::string(a.type_name())));
  Eigen::VectorXf v(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const json& e = a[static_cast<std::size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw FileError(where + "[" + std::to_string(i) + "]: expected a finite number, got " + e.dump());
    v[i] = e.get<float>();
  }
  return v;
}

/// A K x C matrix as K rows of C numbers.
json rowsJson(const Eigen::MatrixXf& m) {
  json rows = json::array();
  for (Eigen::Index k = 0; k < m.rows(); ++k) rows.push_back(vectorJson(m.row(k).transpose()));
  return rows;
}

/// The field `key` of j as K rows of C finite numbers.
Eigen::MatrixXf rowsField(const json& j, const char* key, Eigen::Index K, Eigen::Index C, const std::string& where) {
  const json& rows = field(j, key, where);
  if (!rows.is_array() || static_cast<Eigen::Index>(rows.size()) != K)
    throw FileError(where + ": \"" + key + "\": expected " + std::to_string(K) + " rows (one per key), got " +
                    (rows.is_array() ? std::to_string(rows.size()) : std::string(rows.type_name())));
  Eigen::MatrixXf m(K, C);
  for (Eigen::Index k = 0; k < K; ++k)
    m.row(k) = floats(rows[static_cast<std::size_t>(k)], C, where + ": \"" + key + "\" row " + std::to_string(k)).transpose();
  return m;
}

/// Key times, values, interpolation and (CUBICSPLINE) tangents of a clip.
void writeKeys(json& j, const core::Clip& c) {
  j["interpolation"] = core::enumName(core::kInterpolationNames, c.interpolation);
  j["times"] = c.times;
  j["values"] = rowsJson(c.values);
  if (c.interpolation == core::Interpolation::CubicSpline) {
    j["inTangents"] = rowsJson(c.inTangents);
    j["outTangents"] = rowsJson(c.outTangents);
  }
}

/// writeKeys's fields into c (whose channels are set); tangents absent from a CUBICSPLINE clip are left empty.
void readKeys(const json& j, core::Clip& c, const std::string& where) {
  const json& interp = field(j, "interpolation", where);
  if (!interp.is_string()) throw FileError(where + ": \"interpolation\": expected a string, got " + interp.dump());
  c.interpolation = core::parseEnum(core::kInterpolationNames, interp.get<std::string>(), where + ": \"interpolation\"");
  const json& times = field(j, "times", where);
  if (!times.is_array()) throw FileError(where + ": \"times\": expected an array, got " + times.dump());
  const Eigen::Index K = static_cast<Eigen::Index>(times.size()), C = c.nChannels();
  for (Eigen::Index k = 0; k < K; ++k) {
    const json& t = times[static_cast<std::size_t>(k)];
    if (!t.is_number() || !std::isfinite(t.get<double>()))
      throw FileError(where + ": key " + std::to_string(k) + ": time: expected a finite number, got " + t.dump());
    c.times.push_back(t.get<double>());
  }
  c.values = rowsField(j, "values", K, C, where);
  if (c.interpolation == core::Interpolation::CubicSpline && j.contains("inTangents")) {
    c.inTangents = rowsField(j, "inTangents", K, C, where);
    c.outTangents = rowsField(j, "outTangents", K, C, where);
  }
}

/// A timeline clip's joint tracks: [{"node": "<skin node name>", "path": "rotation", <writeKeys>}, ...].
json jointsJson(const core::SkeletalClip& s, const core::Skin& skin) {
  json tracks = json::array();
  for (const core::NodeTrack& tr : s.tracks) {
    json t;
    t["node"] = skin.nodes[static_cast<std::size_t>(tr.node)].name;
    t["path"] = core::enumName(core::kNodePathNames, tr.path);
    writeKeys(t, tr.keys);
    tracks.push_back(t);
  }
  return tracks;
}

core::SkeletalClip parseJoints(const json& a, const std::string& name, const std::string& where, const core::Rig& rig) {
  if (!a.is_array()) throw FileError(where + ": \"joints\": expected an array, got " + a.dump());
  core::SkeletalClip s;
  s.name = name;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string at = where + ": joint track " + std::to_string(i);
    core::NodeTrack tr;
    const json& node = field(a[i], "node", at);
    tr.node = node.is_string() ? rig.skin.nodeIndex(node.get<std::string>()) : -1;
    if (tr.node < 0)
      throw FileError(at + ": \"node\": expected a skeleton node of rig " + core::quoted(rig.name) + ", got " + node.dump());
    const json& path = field(a[i], "path", at);
    if (!path.is_string()) throw FileError(at + ": \"path\": expected a string, got " + path.dump());
    tr.path = core::parseEnum(core::kNodePathNames, path.get<std::string>(), at + ": \"path\"");
    tr.keys.name = name;
    tr.keys.channels = {"x", "y", "z"};
    if (tr.path == core::NodePath::Rotation) tr.keys.channels.push_back("w");
    readKeys(a[i], tr.keys, at);
    s.tracks.push_back(std::move(tr));
  }
  try {
    if (!s.tracks.empty()) s.validate(rig.skin, where);
  } catch (const InvalidInput& bad) {
    throw FileError(bad.what());
  }
  return s;
}

TimelineClip parseClip(const json& j, const std::string& where, const core::Rig& rig) {
  const Eigen::Index C = rig.nControls();
  TimelineClip c;
  const json& name = field(j, "name", where);
  if (!name.is_string()) throw FileError(where + ": \"name\": expected a string, got " + name.dump());
  c.keys.name = name.get<std::string>();
  c.keys.channels = rig.rules.controls;
  c.fps = number(j, "fps", where);
  c.length = number(j, "length", where);
  c.dense = field(j, "dense", where).is_boolean() && j["dense"].get<bool>();
  readKeys(j, c.keys, where);
  const Eigen::Index K = c.keys.nKeys();
  const json& layer = field(j, "layer", where);
  if (!layer.is_array()) throw FileError(where + ": \"layer\": expected an array, got " + layer.dump());
  for (std::size_t i = 0; i < layer.size(); ++i) {
    const std::string at = where + ": layer " + std::to_string(i);
    OffsetEdit e;
    e.time = number(layer[i], "time", at);
    e.easeFrames = integer(layer[i], "easeFrames", at, 0, 1 << 20);
    e.delta = floats(field(layer[i], "delta", at), C, at + ": delta");
    c.layer.edits.push_back(std::move(e));
  }
  if (j.contains("joints")) c.skeletal = parseJoints(j["joints"], c.keys.name, where, rig);
  try {
    if (c.keys.interpolation != core::Interpolation::CubicSpline || c.keys.inTangents.size() == 0)
      setInterpolation(c.keys, c.keys.interpolation);  // automatic tangents (none written: an older journal)
    if (K > 0) c.keys.validate(where);
  } catch (const InvalidInput& bad) {
    throw FileError(bad.what());
  }
  return c;
}

}  // namespace

std::string recoveryJson(const PlayerSession& s) {
  const PlayerSession::Work w = s.work();
  const core::Rig& rig = s.rig();
  json j;
  j["version"] = kRecoveryVersion;
  j["rig"] = rig.name;
  j["rigPath"] = s.rigPath();
  j["time"] = w.time;
  j["active"] = w.active;
  j["poseEdited"] = w.poseEdited;
  j["clipsEdited"] = w.clipsEdited;
  json x = json::object();
  for (int i = 0; i < rig.nControls(); ++i) x[rig.rules.controls[i]] = w.x[i];
  j["controls"] = x;
  json clips = json::array();
  for (const TimelineClip& c : w.clips) {
    json jc;
    jc["name"] = c.name();
    jc["fps"] = c.fps;
    jc["length"] = c.length;
    jc["dense"] = c.dense;
    writeKeys(jc, c.keys);
    json layer = json::array();
    for (const OffsetEdit& e : c.layer.edits)
      layer.push_back({{"time", e.time}, {"easeFrames", e.easeFrames}, {"delta", vectorJson(e.delta)}});
    jc["layer"] = layer;
    if (!c.skeletal.tracks.empty()) jc["joints"] = jointsJson(c.skeletal, rig.skin);
    clips.push_back(jc);
  }
  j["clips"] = clips;
  return j.dump() + "\n";
}

RecoveredWork parseRecovery(const std::string& text, const std::string& where, const core::Rig& rig) {
  const json j = core::parseCheckedJson(text, where, "recovery file");
  if (!j.is_object()) throw FileError(where + ": not a recovery file: expected a JSON object");
  if (!j.contains("version") || j["version"] != kRecoveryVersion)
    throw FileError(where + ": \"version\": expected " + std::to_string(kRecoveryVersion) + ", got " +
                    (j.contains("version") ? j["version"].dump() : std::string("nothing")));
  RecoveredWork r;
  const json& name = field(j, "rig", where);
  r.rigName = name.is_string() ? name.get<std::string>() : "";
  if (r.rigName != rig.name)
    throw FileError(where + ": \"rig\": the work of rig " + core::quoted(r.rigName) + ", but rig " +
                    core::quoted(rig.name) + " is open");
  if (j.contains("rigPath") && j["rigPath"].is_string()) r.rigPath = j["rigPath"].get<std::string>();
  PlayerSession::Work& w = r.work;
  w.time = number(j, "time", where);
  w.active = integer(j, "active", where, -1, 1 << 20);  // then checked against the clips read
  w.poseEdited = j.value("poseEdited", true);
  w.clipsEdited = j.value("clipsEdited", true);
  w.x = Eigen::VectorXf::Zero(rig.nControls());
  const json& x = field(j, "controls", where);
  if (!x.is_object()) throw FileError(where + ": \"controls\": expected an object, got " + x.dump());
  for (const auto& [control, v] : x.items()) {
    const int c = rig.controlIndex(control);
    if (c < 0) throw FileError(where + ": control " + core::quoted(control) + ": not in rig " + core::quoted(rig.name));
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw FileError(where + ": control " + core::quoted(control) + ": expected a finite number, got " + v.dump());
    w.x[c] = v.get<float>();
  }
  const json& clips = field(j, "clips", where);
  if (!clips.is_array()) throw FileError(where + ": \"clips\": expected an array, got " + clips.dump());
  for (std::size_t i = 0; i < clips.size(); ++i)
    w.clips.push_back(parseClip(clips[i], where + ": clip " + std::to_string(i), rig));
  if (w.active < -1 || w.active >= static_cast<int>(w.clips.size()))
    throw FileError(where + ": \"active\": expected -1.." + std::to_string(w.clips.size() - 1) + ", got " +
                    std::to_string(w.active));
  return r;
}

std::string RecoveryJournal::defaultPath() {
  if (const char* state = std::getenv("XDG_STATE_HOME"); state && *state)
    return std::string(state) + "/faceplay/recovery.json";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.local/state/faceplay/recovery.json";
  return "";
}

bool RecoveryJournal::update(const PlayerSession& s) {
  if (!on() || paused || (written_ && *written_ == s.changeCount())) return false;
  written_ = s.changeCount();
  if (!s.unsaved()) {
    std::error_code ec;
    fs::remove(path_, ec);
    return false;
  }
  const fs::path dir = fs::path(path_).parent_path();
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  core::writeFileAtomic(path_, recoveryJson(s));
  return true;
}

std::optional<RecoveredWork> RecoveryJournal::pending(const PlayerSession& s) const {
  std::error_code ec;
  if (!on() || !fs::exists(path_, ec)) return std::nullopt;
  return parseRecovery(core::readFileText(path_), path_, s.rig());
}

void RecoveryJournal::discard() {
  written_.reset();
  if (!on()) return;
  std::error_code ec;
  fs::remove(path_, ec);
}

}  // namespace fplay::app
