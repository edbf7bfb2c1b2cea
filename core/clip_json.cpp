// clip_json.cpp — authored keyframe tracks → one LINEAR Clip (format and semantics: clip_json.h).
#include "core/clip_json.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_guard.h"
#include "core/text.h"

namespace fplay::core {
namespace {

using nlohmann::json;

struct Track {
  std::string name;
  std::vector<double> t;
  std::vector<double> v;

  /// Linear between keys, held outside them.
  double at(double time) const {
    if (time <= t.front()) return v.front();
    if (time >= t.back()) return v.back();
    const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
    const double s = (time - t[k]) / (t[k + 1] - t[k]);
    return (1.0 - s) * v[k] + s * v[k + 1];
  }
};

double finiteNumber(const json& j, const std::string& ctx) {
  if (!j.is_number()) throw InvalidInput(ctx + ": expected a number, got " + j.dump());
  const double d = j.get<double>();
  if (!std::isfinite(d)) throw InvalidInput(ctx + ": expected a finite number, got " + describe(d));
  return d;
}

}  // namespace

Clip parseClipJson(const std::string& text, const std::string& where) {
  json doc = parseCheckedJson(text, where, "clip");  // depth and ranges first (json_guard.h)
  if (!doc.is_object()) throw InvalidInput(where + ": expected a JSON object, got " + doc.dump().substr(0, 40));
  if (doc.contains("version") && !(doc["version"].is_number_integer() && doc["version"].get<int>() == 1))
    throw InvalidInput(where + ": version: expected 1, got " + doc["version"].dump());
  Clip clip;
  if (doc.contains("name")) {
    if (!doc["name"].is_string()) throw InvalidInput(where + ": name: expected a string, got " + doc["name"].dump());
    clip.name = doc["name"].get<std::string>();
  }
  if (!doc.contains("tracks") || !doc["tracks"].is_object() || doc["tracks"].empty())
    throw InvalidInput(where + ": tracks: expected an object of one or more control tracks");
  std::vector<Track> tracks;
  std::vector<double> times;
  for (const auto& [name, keys] : doc["tracks"].items()) {
    const std::string ctx = where + ": track " + quoted(name);
    if (!keys.is_array() || keys.empty()) throw InvalidInput(ctx + ": expected an array of [time, value] keys");
    Track tr;
    tr.name = name;
    for (size_t k = 0; k < keys.size(); ++k) {
      const std::string kctx = ctx + " key " + std::to_string(k);
      if (!keys[k].is_array() || keys[k].size() != 2)
        throw InvalidInput(kctx + ": expected [time, value], got " + keys[k].dump());
      const double t = finiteNumber(keys[k][0], kctx + " time");
      const double v = finiteNumber(keys[k][1], kctx + " value");
      if (!tr.t.empty() && !(t > tr.t.back()))
        throw InvalidInput(kctx + ": expected a time after " + describe(tr.t.back()) + ", got " + describe(t));
      tr.t.push_back(t);
      tr.v.push_back(v);
      times.push_back(t);
    }
    tracks.push_back(std::move(tr));
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  clip.times = times;
  clip.interpolation = Interpolation::Linear;
  clip.values.resize(static_cast<Eigen::Index>(times.size()), static_cast<Eigen::Index>(tracks.size()));
  for (size_t c = 0; c < tracks.size(); ++c) {
    clip.channels.push_back(tracks[c].name);
    for (size_t k = 0; k < times.size(); ++k)
      clip.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = static_cast<float>(tracks[c].at(times[k]));
  }
  clip.validate(where);
  return clip;
}

Clip loadClipJson(const std::string& path) {
  Clip clip = parseClipJson(readFileText(path), path);
  if (clip.name.empty()) clip.name = std::filesystem::path(path).stem().string();
  return clip;
}

}  // namespace fplay::core
