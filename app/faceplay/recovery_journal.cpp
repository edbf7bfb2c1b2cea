// recovery_journal.cpp — the unsaved work ↔ JSON, and when to write it (recovery_journal.h).
#include "app/faceplay/recovery_journal.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/faceplay/clip_edit.h"
#include "core/error.h"
#include "core/file_io.h"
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
  const json& interp = field(j, "interpolation", where);
  if (!interp.is_string()) throw FileError(where + ": \"interpolation\": expected a string, got " + interp.dump());
  const core::Interpolation interpolation =
      core::parseEnum(core::kInterpolationNames, interp.get<std::string>(), where + ": \"interpolation\"");
  const json& times = field(j, "times", where);
  const json& values = field(j, "values", where);
  if (!times.is_array() || !values.is_array() || times.size() != values.size())
    throw FileError(where + ": \"times\" and \"values\": expected arrays of the same length");
  const Eigen::Index K = static_cast<Eigen::Index>(times.size());
  c.keys.values.resize(K, C);
  for (Eigen::Index k = 0; k < K; ++k) {
    const std::string at = where + ": key " + std::to_string(k);
    const json& t = times[static_cast<std::size_t>(k)];
    if (!t.is_number() || !std::isfinite(t.get<double>()))
      throw FileError(at + ": time: expected a finite number, got " + t.dump());
    c.keys.times.push_back(t.get<double>());
    c.keys.values.row(k) = floats(values[static_cast<std::size_t>(k)], C, at + ": values").transpose();
  }
  const json& layer = field(j, "layer", where);
  if (!layer.is_array()) throw FileError(where + ": \"layer\": expected an array, got " + layer.dump());
  for (std::size_t i = 0; i < layer.size(); ++i) {
    const std::string at = where + ": layer " + std::to_string(i);
    OffsetEdit e;
    e.time = number(layer[i], "time", at);
    e.easeFrames = static_cast<int>(number(layer[i], "easeFrames", at));
    e.delta = floats(field(layer[i], "delta", at), C, at + ": delta");
    c.layer.edits.push_back(std::move(e));
  }
  try {
    if (K > 0) c.keys.validate(where);
    setInterpolation(c.keys, interpolation);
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
    jc["interpolation"] = core::enumName(core::kInterpolationNames, c.keys.interpolation);
    jc["times"] = c.keys.times;
    json rows = json::array();
    for (int k = 0; k < c.keys.nKeys(); ++k) rows.push_back(vectorJson(c.keys.values.row(k).transpose()));
    jc["values"] = rows;
    json layer = json::array();
    for (const OffsetEdit& e : c.layer.edits)
      layer.push_back({{"time", e.time}, {"easeFrames", e.easeFrames}, {"delta", vectorJson(e.delta)}});
    jc["layer"] = layer;
    clips.push_back(jc);
  }
  j["clips"] = clips;
  return j.dump() + "\n";
}

RecoveredWork parseRecovery(const std::string& text, const std::string& where, const core::Rig& rig) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw FileError(where + ": not a recovery file: its JSON does not parse");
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
  w.active = static_cast<int>(number(j, "active", where));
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
