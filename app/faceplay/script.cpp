// script.cpp — script parsing and validation.
#include "app/faceplay/script.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "core/bounded_read.h"
#include "core/confined_path.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_guard.h"
#include "core/text.h"

namespace fplay::app {

namespace {
enum class Arg { String, Number, Integer, Bool, Point, Point3 };
const std::map<std::string, std::vector<std::pair<const char*, Arg>>>& actionTable() {
  static const std::map<std::string, std::vector<std::pair<const char*, Arg>>> t = {
      {"set_slider", {{"control", Arg::String}, {"value", Arg::Number}}},
      {"play", {}}, {"pause", {}}, {"seek", {{"time", Arg::Number}}}, {"step", {{"frames", Arg::Integer}}},
      {"key", {}}, {"delete_key", {}}, {"undo", {}}, {"redo", {}},
      {"save_pose", {{"path", Arg::String}}}, {"load_pose", {{"path", Arg::String}}},
      {"import_clip", {{"path", Arg::String}}}, {"export_clip", {{"path", Arg::String}}},
      {"open_rig", {{"path", Arg::String}}}, {"set_repr", {{"name", Arg::String}}},
      {"toggle", {{"what", Arg::String}}}, {"frame", {}},
      {"screenshot", {{"path", Arg::String}}}, {"dump_state", {{"path", Arg::String}}},
      {"mouse_drag", {{"button", Arg::String}, {"from", Arg::Point}, {"to", Arg::Point}}},
      {"scroll", {{"notches", Arg::Number}}}, {"press_key", {{"key", Arg::String}}}, {"quit", {}},
      // the review window's (review_script.h)
      {"review_answer", {{"answer", Arg::String}, {"confidence", Arg::Number}}},
      {"review_comment", {{"text", Arg::String}}},
      // timeline (clip_edit.h), files, quitting and help
      {"new_clip", {{"length", Arg::Number}, {"fps", Arg::Number}}}, {"set_clip_length", {{"length", Arg::Number}}},
      {"move_key", {{"key", Arg::Number}, {"time", Arg::Number}}}, {"copy_key", {{"key", Arg::Number}}},
      {"paste_key", {}}, {"set_interpolation", {{"name", Arg::String}}}, {"set_ease", {{"frames", Arg::Number}}},
      {"export_clip_only", {{"path", Arg::String}}}, {"drop", {{"path", Arg::String}}}, {"request_quit", {}},
      {"answer", {{"button", Arg::String}}}, {"open_menu", {{"name", Arg::String}}},
      {"show_help", {{"page", Arg::String}}}, {"next_frame", {}},
      {"pick", {}}, {"drag", {}}, {"release", {}}, {"pin", {}}, {"set_manipulation", {}}};
  return t;
}
/// Actions that take exactly one of several arguments, and optional typed ones.
const std::map<std::string, std::vector<std::pair<const char*, Arg>>>& oneOfTable() {
  static const std::map<std::string, std::vector<std::pair<const char*, Arg>>> t = {
      {"pick", {{"at", Arg::Point}, {"vertex", Arg::Number}}},
      {"pin", {{"at", Arg::Point}, {"vertex", Arg::Number}}},
      {"drag", {{"to", Arg::Point}, {"goal", Arg::Point3}, {"by", Arg::Point3}}}};
  return t;
}
const std::map<std::string, std::vector<std::pair<const char*, Arg>>>& optionalTable() {
  static const std::map<std::string, std::vector<std::pair<const char*, Arg>>> t = {
      {"drag", {{"steps", Arg::Integer}}},
      {"set_manipulation", {{"alpha", Arg::Number}, {"beta", Arg::Number}, {"mu", Arg::Number},
                            {"influence", Arg::Number}}}};
  return t;
}
bool ofType(const nlohmann::json& v, Arg a) {
  switch (a) {
    case Arg::String: return v.is_string();
    case Arg::Number: return v.is_number();
    case Arg::Integer:  // read as int by the player: integral and in range, never an undefined conversion
      return v.is_number() && core::integralValue(v.get<double>(), -1'000'000, 1'000'000).has_value();
    case Arg::Bool: return v.is_boolean();
    case Arg::Point: return v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number();
    case Arg::Point3:
      return v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number();
  }
  return false;
}
const char* typeName(Arg a) {
  switch (a) {
    case Arg::String: return "a string";
    case Arg::Number: return "a number";
    case Arg::Integer: return "an integer in [-1000000, 1000000]";
    case Arg::Bool: return "true or false";
    case Arg::Point: return "[x, y]";
    case Arg::Point3: return "[x, y, z]";
  }
  return "";
}
}  // namespace

std::vector<ScriptEvent> parseScript(const std::string& text, const std::string& where, const std::string& baseDir) {
  // depth, 32-bit integers, float range (json_guard.h) before parsing
  nlohmann::json j = core::parseCheckedJson(text, where, "script");
  if (!j.is_object() || !j.contains("events") || !j["events"].is_array())
    throw FileError(where + ": expected {\"events\": [...]}, got " + std::string(j.type_name()) +
                    (j.is_object() ? " without an \"events\" array" : ""));
  std::vector<ScriptEvent> out;
  double prev = 0.0;
  for (std::size_t i = 0; i < j["events"].size(); ++i) {
    const nlohmann::json& e = j["events"][i];
    const std::string at = where + ": event " + std::to_string(i);
    if (!e.is_object()) throw FileError(at + ": expected an object, got " + e.dump());
    if (!e.contains("do") || !e["do"].is_string())
      throw FileError(at + ": \"do\": expected an action name, got " + (e.contains("do") ? e["do"].dump() : "nothing"));
    const std::string action = e["do"].get<std::string>();
    const auto it = actionTable().find(action);
    if (it == actionTable().end()) {
      std::string list;
      for (const auto& [name, args] : actionTable()) list += (list.empty() ? "" : ", ") + name;
      throw FileError(at + ": \"do\": expected one of " + list + ", got \"" + action + "\"");
    }
    const std::string atA = at + " (\"" + action + "\")";
    if (!e.contains("t") || !e["t"].is_number() || e["t"].get<double>() < 0.0)
      throw FileError(atA + ": \"t\": expected seconds >= 0, got " + (e.contains("t") ? e["t"].dump() : "nothing"));
    const double t = e["t"].get<double>();
    if (t < prev)
      throw FileError(atA + ": \"t\": expected >= " + std::to_string(prev) + " (events in time order), got " +
                      std::to_string(t));
    prev = t;
    for (const auto& [name, type] : it->second)
      if (!e.contains(name) || !ofType(e[name], type))
        throw FileError(atA + ": \"" + name + "\": expected " + typeName(type) + ", got " +
                        (e.contains(name) ? e[name].dump() : "nothing"));
    if (const auto one = oneOfTable().find(action); one != oneOfTable().end()) {
      std::string names;
      int given = 0;
      for (const auto& [name, type] : one->second) {
        names += std::string(names.empty() ? "" : " or ") + "\"" + name + "\"";
        if (!e.contains(name)) continue;
        ++given;
        if (!ofType(e[name], type))
          throw FileError(atA + ": \"" + name + "\": expected " + typeName(type) + ", got " + e[name].dump());
      }
      if (given != 1) throw FileError(atA + ": expected exactly one of " + names + ", got " + std::to_string(given));
    }
    if (const auto opt = optionalTable().find(action); opt != optionalTable().end())
      for (const auto& [name, type] : opt->second)
        if (e.contains(name) && !ofType(e[name], type))
          throw FileError(atA + ": \"" + name + "\": expected " + typeName(type) + ", got " + e[name].dump());
    if (e.contains("steps") && !ofType(e["steps"], Arg::Integer))  // mouse_drag's optional int
      throw FileError(atA + ": \"steps\": expected " + typeName(Arg::Integer) + ", got " + e["steps"].dump());
    nlohmann::json args = e;
    if (!baseDir.empty())
      for (const char* key : {"path", "hss"})
        if (args.contains(key) && args[key].is_string()) {
          const std::string ref = args[key].get<std::string>(), what = atA + ": \"" + key + "\"";
          std::error_code ec;
          if (action == "drop" && std::filesystem::is_directory(std::filesystem::path(baseDir) / ref, ec)) {
            // a dropped OBJ folder: confined like a file inside it (the folder itself is not a regular file)
            static const std::string probe = "/.fplay-folder";
            const std::string inside = core::confinedPath(baseDir, ref + probe, what);
            args[key] = inside.substr(0, inside.size() - probe.size());
          } else {
            args[key] = core::confinedPath(baseDir, ref, what);
          }
        }
    out.push_back({t, action, std::move(args)});
  }
  return out;
}

std::vector<ScriptEvent> loadScript(const std::string& path) {
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  return parseScript(core::readFileText(path), path, dir);
}

}  // namespace fplay::app
