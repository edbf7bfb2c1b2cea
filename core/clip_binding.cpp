// clip_binding.cpp — clip channel → rig control binding and the control-clip conversion (clip_binding.h).
#include "core/clip_binding.h"

#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() > suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

/// Live Link Face's head and eye rotations (radians, not blendshape weights), lower-cased.
bool isRotationChannel(const std::string& lowerName) {
  static const std::unordered_set<std::string> kRot = {"headyaw",     "headpitch",     "headroll",
                                                       "lefteyeyaw",  "lefteyepitch",  "lefteyeroll",
                                                       "righteyeyaw", "righteyepitch", "righteyeroll"};
  return kRot.count(lowerName) != 0;
}

/// Throws unless `binding` has one entry per clip channel and every control index is in [0, nControls).
void checkBinding(const Clip& clip, const ClipBinding& binding, int nControls, const char* fn) {
  if (static_cast<int>(binding.controlsOfChannel.size()) != clip.nChannels())
    throw InvalidInput(std::string(fn) + ": binding: expected " + std::to_string(clip.nChannels()) +
                       " channel entries (one per clip channel), got " +
                       std::to_string(binding.controlsOfChannel.size()));
  for (int ch = 0; ch < clip.nChannels(); ++ch)
    for (int c : binding.controlsOfChannel[ch])
      if (c < 0 || c >= nControls)
        throw InvalidInput(std::string(fn) + ": channel " + std::to_string(ch) + " '" + clip.channels[ch] +
                           "': control index expected 0.." + std::to_string(nControls - 1) + ", got " +
                           std::to_string(c));
}

}  // namespace

ClipBinding bindClip(const Clip& clip, const RigRules& rules) {
  ClipBinding b;
  const int C = clip.nChannels(), N = rules.nControls();
  b.controlsOfChannel.assign(C, {});
  std::unordered_map<std::string, int> exact, folded;
  for (int i = 0; i < N; ++i) {
    exact.emplace(rules.controls[i], i);
    folded.emplace(toLower(rules.controls[i]), i);
  }
  std::vector<char> driven(N, 0);
  for (int ch = 0; ch < C; ++ch) {
    const std::string& name = clip.channels[ch];
    const std::string lname = toLower(name);
    std::vector<int>& out = b.controlsOfChannel[ch];
    if (isRotationChannel(lname)) {
      b.unmapped.push_back(name);
      continue;
    }
    // 1. exact, 2. case-insensitive.
    if (auto it = exact.find(name); it != exact.end()) {
      out.push_back(it->second);
    } else if (auto it2 = folded.find(lname); it2 != folded.end()) {
      out.push_back(it2->second);
    } else {
      // 3. ARKit "...Left"/"...Right" ↔ "..._L"/"..._R".
      std::string side;
      if (endsWith(lname, "left"))
        side = lname.substr(0, lname.size() - 4) + "_l";
      else if (endsWith(lname, "right"))
        side = lname.substr(0, lname.size() - 5) + "_r";
      if (!side.empty()) {
        if (auto it3 = folded.find(side); it3 != folded.end()) out.push_back(it3->second);
      }
      // 4. a control split in two: the channel drives both halves.
      if (out.empty()) {
        const auto l = folded.find(lname + "_l"), r = folded.find(lname + "_r");
        if (l != folded.end() && r != folded.end()) {
          out.push_back(l->second);
          out.push_back(r->second);
        }
      }
    }
    if (out.empty()) b.unmapped.push_back(name);
    for (int c : out) driven[c] = 1;
  }
  for (int i = 0; i < N; ++i)
    if (!driven[i]) b.undriven.push_back(rules.controls[i]);
  return b;
}

Eigen::VectorXf sampleControls(const Clip& clip, const ClipBinding& binding, int nControls, double t) {
  checkBinding(clip, binding, nControls, "sampleControls");
  const Eigen::VectorXf v = clip.sample(t);
  Eigen::VectorXf x = Eigen::VectorXf::Zero(nControls);
  // Last channel first, so that the first channel driving a control is the one whose value stays.
  for (int ch = clip.nChannels() - 1; ch >= 0; --ch)
    for (int c : binding.controlsOfChannel[ch]) x[c] = v[ch];
  return x;
}

Clip toControlClip(const Clip& clip, const ClipBinding& binding, const RigRules& rules,
                   const ControlClipOptions& options) {
  if (clip.nKeys() == 0) throw InvalidInput("clip " + quoted(clip.name) + ": expected at least one key, got 0");
  const int N = rules.nControls();
  checkBinding(clip, binding, N, "toControlClip");
  // source[ci]: the first clip channel driving control ci (-1: none); driven: those controls in first-driven order.
  std::vector<int> source(static_cast<std::size_t>(N), -1), driven;
  for (int ch = 0; ch < clip.nChannels(); ++ch)
    for (int ci : binding.controlsOfChannel[ch])
      if (source[ci] < 0) {
        source[ci] = ch;
        driven.push_back(ci);
      }
  std::vector<int> columns = driven;
  if (options.allControls) {
    columns.resize(static_cast<std::size_t>(N));
    for (int ci = 0; ci < N; ++ci) columns[ci] = ci;
  }

  const bool cubic = clip.interpolation == Interpolation::CubicSpline;
  const bool tangents = cubic && !options.linear;
  auto checkShape = [&](const Eigen::MatrixXf& m, const char* what) {
    if (m.rows() != clip.nKeys() || m.cols() != clip.nChannels())
      throw InvalidInput("clip " + quoted(clip.name) + ": " + what + ": expected " + std::to_string(clip.nKeys()) +
                         " x " + std::to_string(clip.nChannels()) + " (keys x channels), got " +
                         std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
  };
  checkShape(clip.values, "values");
  if (tangents) {
    checkShape(clip.inTangents, "inTangents");
    checkShape(clip.outTangents, "outTangents");
  }
  Clip out;
  out.name = clip.name;
  out.times = clip.times;
  out.interpolation = cubic && options.linear ? Interpolation::Linear : clip.interpolation;
  const Eigen::Index K = clip.nKeys(), J = static_cast<Eigen::Index>(columns.size());
  out.values = Eigen::MatrixXf::Zero(K, J);
  if (tangents) {
    out.inTangents = Eigen::MatrixXf::Zero(K, J);
    out.outTangents = Eigen::MatrixXf::Zero(K, J);
  }
  for (Eigen::Index j = 0; j < J; ++j) {
    const int ci = columns[static_cast<std::size_t>(j)];
    out.channels.push_back(rules.controls[ci]);
    const int ch = source[ci];
    if (ch < 0) continue;  // undriven (allControls only): stays 0
    out.values.col(j) = clip.values.col(ch);
    if (tangents) {
      out.inTangents.col(j) = clip.inTangents.col(ch);
      out.outTangents.col(j) = clip.outTangents.col(ch);
    }
  }
  return out;
}

std::vector<int> controlIndices(const std::vector<std::string>& channels, const RigRules& rules,
                                const std::string& where) {
  std::vector<int> out;
  out.reserve(channels.size());
  for (const std::string& name : channels) {
    int c = -1;
    for (int i = 0; i < rules.nControls() && c < 0; ++i)
      if (rules.controls[i] == name) c = i;
    if (c < 0)
      throw InvalidInput(where + ": clip channel " + quoted(name) +
                         " names no rig control (controls: " + listNames(rules.controls) + ")");
    out.push_back(c);
  }
  return out;
}

}  // namespace fplay::core
