// rig_animation.cpp — an animation file bound to a rig: control clips and skeletal clips (rig_animation.h).
#include "core/rig_animation.h"

#include <algorithm>
#include <filesystem>

#include "core/clip_json.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/head_skin.h"
#include "core/livelink_csv.h"
#include "core/text.h"

namespace fplay::core {

double RigAnimation::endTime() const {
  const double c = controls.nKeys() > 0 ? controls.endTime() : 0.0;
  return skeletal.tracks.empty() ? c : std::max(c, skeletal.endTime());
}

SkeletalClip bindSkeletalClip(const SkeletalClip& clip, const std::vector<std::string>& nodeNames, const Skin& skin,
                              std::vector<std::string>& unmapped) {
  SkeletalClip out;
  out.name = clip.name;
  for (const NodeTrack& tr : clip.tracks) {
    const std::string name = tr.node >= 0 && tr.node < static_cast<int>(nodeNames.size())
                                 ? nodeNames[static_cast<std::size_t>(tr.node)]
                                 : "node" + std::to_string(tr.node);
    const int n = skin.nodeIndex(name);
    if (n < 0) {
      unmapped.push_back(name + " " + enumName(kNodePathNames, tr.path));
      continue;
    }
    NodeTrack bound = tr;
    bound.node = n;
    out.tracks.push_back(std::move(bound));
  }
  return out;
}

namespace {

/// One source clip (control channels) + its skeletal part, bound; `extraUnmapped` are channels already known to
/// drive nothing (skeletal tracks on other nodes).
RigAnimation bindAnimation(const Clip& source, SkeletalClip skeletal, std::vector<std::string> extraUnmapped,
                           const Rig& rig, const ControlClipOptions& options, bool liveLink) {
  RigAnimation a;
  const ClipBinding b = bindClip(source, rig.rules);
  std::vector<std::string> used;
  if (liveLink) skeletal = headEyeTracks(source, rig.skin, &used);
  const bool anyControl =
      std::any_of(b.controlsOfChannel.begin(), b.controlsOfChannel.end(), [](const auto& c) { return !c.empty(); });
  const bool drives = anyControl || !skeletal.tracks.empty();
  for (const auto& u : b.unmapped)
    if (std::find(used.begin(), used.end(), u) == used.end()) a.unmapped.push_back(u);
  a.unmapped.insert(a.unmapped.end(), extraUnmapped.begin(), extraUnmapped.end());
  a.sourceChannels = source.nChannels() + (liveLink ? 0 : static_cast<int>(skeletal.tracks.size() + extraUnmapped.size()));
  if (!drives) {
    std::vector<std::string> channels = source.channels;
    channels.insert(channels.end(), extraUnmapped.begin(), extraUnmapped.end());
    const bool joints = rig.skin.present();
    throw InvalidInput(std::string("no clip channel drives a control") + (joints ? " or joint" : "") + " of rig " +
                       quoted(rig.name) + " (" + std::to_string(channels.size()) + " channels, " +
                       std::to_string(rig.nControls()) + " controls" +
                       (joints ? ", " + std::to_string(rig.skin.nJoints()) + " joints" : std::string()) +
                       "): clip " + quoted(source.name) + ", channels: " + listNames(channels));
  }
  if (anyControl && source.nKeys() > 0) {
    a.controls = toControlClip(source, b, rig.rules, options);
  } else {
    a.controls = Clip();
    a.controls.name = source.name;
  }
  a.skeletal = std::move(skeletal);
  a.skeletal.name = source.name;
  return a;
}

}  // namespace

std::vector<RigAnimation> loadRigAnimations(const std::string& path, const Rig& rig, const ControlClipOptions& options) {
  const std::string ext = fileExtension(path);
  std::vector<RigAnimation> out;
  try {
    if (ext == ".csv" || ext == ".json") {
      Clip c = ext == ".csv" ? loadLiveLinkCsv(path) : loadClipJson(path);
      if (c.name.empty()) c.name = std::filesystem::path(path).stem().string();
      out.push_back(bindAnimation(c, SkeletalClip(), {}, rig, options, ext == ".csv"));
    } else if (ext == ".glb" || ext == ".gltf") {
      const GltfAnimations g = loadGltfAnimations(path);
      if (g.clips.empty() && g.skeletal.empty())
        throw FileError(path + ": expected at least one animation, got none");
      std::vector<std::string> names;  // animations in file order: control clips, then skeletal-only ones
      for (const Clip& c : g.clips) names.push_back(c.name);
      for (const SkeletalClip& s : g.skeletal)
        if (std::find(names.begin(), names.end(), s.name) == names.end()) names.push_back(s.name);
      for (const std::string& name : names) {
        Clip source;
        source.name = name;
        for (const Clip& c : g.clips)
          if (c.name == name) source = c;
        std::vector<std::string> unmapped;
        SkeletalClip skeletal;
        skeletal.name = name;
        for (const SkeletalClip& s : g.skeletal)
          if (s.name == name) skeletal = bindSkeletalClip(s, g.nodeNames, rig.skin, unmapped);
        RigAnimation a = bindAnimation(source, std::move(skeletal), unmapped, rig, options, false);
        if (names.size() > 1)
          for (auto& u : a.unmapped) u = name + ": " + u;
        out.push_back(std::move(a));
      }
    } else {
      throw FileError(path + ": clip: expected a .csv (Live Link Face), .json (authored tracks) or .glb/.gltf file, "
                      "got " + quoted(ext));
    }
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw InvalidInput(path + ": " + what);
  }
  return out;
}

}  // namespace fplay::core
