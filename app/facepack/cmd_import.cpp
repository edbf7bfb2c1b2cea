// cmd_import.cpp — `facepack import <obj-folder | rig.glb | clip.csv> -o out.glb`: build a rig file from an OBJ
// folder (ICT-FaceKit: jaw fitted by default) or a glTF, optionally adding clips (Live Link Face CSV, or authored
// control tracks as JSON: core/clip_json.h). scripts/make-assets.sh builds assets/ with it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "app/facepack/read_limits_option.h"
#include "core/clip_binding.h"
#include "core/clip_json.h"
#include "core/head_skin.h"
#include "core/rig_animation.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/gltf_quantize.h"
#include "core/identity_targets.h"
#include "core/jaw_fit.h"
#include "core/livelink_csv.h"
#include "core/obj_folder_io.h"
#include "core/rig_io.h"
#include "core/text.h"

namespace fplay::app {
namespace {

struct ImportOptions {
  std::string input;
  std::string output;
  std::string rig;                 ///< base rig for a clip.csv input
  std::vector<std::string> clips;  ///< extra clips: Live Link CSVs or clip JSONs
  std::vector<std::string> dropMaterials;  ///< OBJ folder: materials left out
  std::vector<std::string> materialColors; ///< OBJ folder: NAME=R,G,B
  std::vector<std::string> irises;         ///< OBJ folder: eyeball NAME=R,G,B
  std::string eyeLeft, eyeRight;           ///< OBJ folder: SHELL[,MATERIAL...] of each eyeball → a head skin
  bool fitJaw = false, noJawFit = false, quiet = false, noIdentity = false, sparseTargets = false,
       identitiesAsTargets = false;
  float quantizeTargets = 0.0f;            ///< --quantize-targets TOL (mesh units); 0 = off
  core::ReadLimits limits;
};

/// "NAME=R,G,B" (linear, each in [0, 1]) → (NAME, RGB); `option` names the option in the error.
std::pair<std::string, Eigen::Vector3f> parseNamedColor(const std::string& s, const std::string& option) {
  const auto eq = s.find('=');
  float c[3] = {0, 0, 0};
  char tail = 0;
  if (eq == std::string::npos || eq == 0 ||
      std::sscanf(s.c_str() + eq + 1, "%f,%f,%f%c", &c[0], &c[1], &c[2], &tail) != 3 ||
      !std::all_of(c, c + 3, [](float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }))
    throw InvalidInput("import: " + option + ": expected NAME=R,G,B with R, G, B in [0, 1], got " +
                       core::quoted(s));
  return {s.substr(0, eq), Eigen::Vector3f(c[0], c[1], c[2])};
}

/// Adds the animations of `path` (Live Link CSV, authored JSON, or a glTF's weights and joint tracks) to the rig;
/// one that drives nothing is an error (core::loadRigAnimations).
/// "a,b,c" → {a, b, c} (empty items dropped).
std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = std::min(s.find(',', start), s.size());
    if (comma > start) out.push_back(s.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

void addClip(core::Rig& rig, const std::string& path) {
  const bool authored = core::fileExtension(path) == ".json";
  for (core::RigAnimation& a : core::loadRigAnimations(path, rig)) {
    if (authored && !a.unmapped.empty())  // authored tracks name controls: a typo is an error
      throw InvalidInput(path + ": track(s) " + core::listNames(a.unmapped) + " name no control of rig \"" +
                         rig.name + "\" (controls: " + core::listNames(rig.rules.controls) + ")");
    if (!a.unmapped.empty()) {
      std::string names;
      for (size_t i = 0; i < a.unmapped.size(); ++i) names += (i ? ", " : "") + a.unmapped[i];
      std::fprintf(stderr, "facepack import: %s: %zu channel(s) drive no rig control: %s\n", path.c_str(),
                   a.unmapped.size(), names.c_str());
    }
    const double seconds = a.controls.nKeys() > 0 ? a.controls.duration() : a.endTime();
    std::printf("clip \"%s\": %d keys, %.2f s, %d of %d channels mapped%s\n", a.name().c_str(), a.controls.nKeys(),
                seconds, a.sourceChannels - static_cast<int>(a.unmapped.size()), a.sourceChannels,
                a.skeletal.tracks.empty() ? ""
                                          : (", " + std::to_string(a.skeletal.tracks.size()) + " joint tracks").c_str());
    // A rig's clips name rig controls (clip.h): one channel per driven control, in clip-channel order (a channel
    // driving a split control, e.g. CheekPuff -> cheekPuff_L/_R, becomes two channels with the same values).
    if (a.controls.nKeys() > 0) rig.clips.push_back(std::move(a.controls));
    if (!a.skeletal.tracks.empty()) rig.skeletalClips.push_back(std::move(a.skeletal));
  }
}

void runImport(const ImportOptions& o) {
  namespace fs = std::filesystem;
  if (o.fitJaw && o.noJawFit) throw InvalidInput("import: --fit-jaw and --no-jaw-fit are mutually exclusive");
  std::vector<std::string> inputs = o.clips;
  inputs.push_back(o.input);
  inputs.push_back(o.rig);
  core::checkOutputIsNotInput(o.output, inputs);
  ProgressBar bar(o.quiet);
  core::Rig rig;
  std::vector<std::vector<std::string>> eyeMaterials;  // left, right: shell first
  std::vector<std::vector<int>> groups;                // their vertices, in groupMaterials order
  std::vector<std::string> clips = o.clips;
  const std::string ext = core::fileExtension(o.input);
  bool fromFolder = false;
  if (ext == ".csv") {
    if (o.rig.empty()) throw InvalidInput("import " + o.input + ": a clip.csv input needs --rig <rig.glb|folder>");
    rig = core::loadRig(o.rig, bar.callback(), o.limits);
    fromFolder = fs::is_directory(o.rig);
    clips.insert(clips.begin(), o.input);
  } else {
    if (!o.rig.empty()) throw InvalidInput("import: --rig applies only to a clip.csv input, got " + o.input);
    fromFolder = fs::is_directory(o.input);
    if ((!o.dropMaterials.empty() || !o.materialColors.empty() || !o.irises.empty()) && !fromFolder)
      throw InvalidInput("import: --drop-material, --material-color and --iris apply only to an OBJ folder input, "
                         "got " + o.input);
    core::ObjFolderOptions objOptions{o.dropMaterials, {}, {}, {}};
    for (const auto& mc : o.materialColors)
      objOptions.materialColors.push_back(parseNamedColor(mc, "--material-color"));
    for (const auto& ic : o.irises) objOptions.irises.push_back(parseNamedColor(ic, "--iris"));
    if (!o.eyeLeft.empty() || !o.eyeRight.empty()) {
      if (o.eyeLeft.empty() || o.eyeRight.empty() || !fromFolder)
        throw InvalidInput("import: --eye-left and --eye-right go together, and only with an OBJ folder input");
      eyeMaterials = {splitList(o.eyeLeft), splitList(o.eyeRight)};
      for (const auto& eye : eyeMaterials)
        objOptions.groupMaterials.insert(objOptions.groupMaterials.end(), eye.begin(), eye.end());
    }
    rig = fromFolder ? core::loadObjFolder(o.input, bar.callback(), objOptions, &groups)
                     : core::loadRig(o.input, bar.callback(), o.limits);
  }
  bar.finish();
  const bool ict = fromFolder && core::isIctFolder(ext == ".csv" ? o.rig : o.input);
  if (!o.noJawFit && (o.fitJaw || (ict && !rig.jaw.present))) {
    const core::JawFitReport r = core::fitJaw(rig);
    std::printf("jaw fit (%zu targets:", r.fittedTargets.size());
    for (const auto& t : r.fittedTargets) std::printf(" %s", t.c_str());
    std::printf("): open angle %.2f deg; residual RMS %.4f -> %.4f, max %.4f -> %.4f (mesh units); "
                "rebuilt RMS %.2e, max %.2e\n",
                r.openAngle * 57.29577951308232, r.rmsBefore, r.rmsAfter, r.maxBefore, r.maxAfter, r.rmsRebuilt,
                r.maxRebuilt);
  }
  if (!eyeMaterials.empty()) {  // after the jaw fit: the jaw is a joint of the head skin
    core::EyeVertices eyes[2];
    std::size_t g = 0;
    for (int e = 0; e < 2; ++e)
      for (std::size_t m = 0; m < eyeMaterials[static_cast<std::size_t>(e)].size(); ++m, ++g) {
        if (m == 0) eyes[e].shell = groups[g];
        eyes[e].all.insert(eyes[e].all.end(), groups[g].begin(), groups[g].end());
      }
    rig.skin = core::makeHeadSkin(rig, eyes[0], eyes[1], o.input);
    const auto& q = rig.skin.nodes[1].rest.t;
    std::printf("head skin: neck pivot (%.3f, %.3f, %.3f), eye centres", q.x(), q.y(), q.z());
    for (const char* eye : {"eye_L", "eye_R"}) {
      const int n = rig.skin.nodeIndex(eye);
      const Eigen::Vector3f c = q + rig.skin.nodes[static_cast<std::size_t>(n)].rest.t;
      std::printf(" %s (%.3f, %.3f, %.3f)", eye, c.x(), c.y(), c.z());
    }
    std::printf(" (mesh units)\n");
  }
  if (o.identitiesAsTargets) {
    if (o.noIdentity)
      throw InvalidInput("import: --no-identity and --identities-as-targets: expected one of them, got both");
    const int K = rig.identity.nModes();
    if (K == 0)
      throw InvalidInput("import --identities-as-targets: rig " + core::quoted(rig.name) + " has no identity modes");
    rig = core::identityModesAsTargets(std::move(rig));
    std::printf("identity modes as targets: %d appended to B (%d targets), rig %s\n", K, rig.nTargets(),
                rig.name.c_str());
  }
  if (o.noIdentity) rig.identity = core::IdentityBasis();
  for (const auto& csv : clips) addClip(rig, csv);
  rig.validate(o.output);
  if (o.quantizeTargets > 0.0f) {
    if (core::fileExtension(o.output) != ".glb" || !o.sparseTargets)
      throw InvalidInput("import: --quantize-targets: expected a .glb output and --sparse-targets, got " +
                         core::quoted(o.output) + (o.sparseTargets ? "" : " without --sparse-targets"));
    core::TargetQuantizationReport q;
    core::writeFileAtomic(o.output, core::quantizeMorphTargets(core::gltfBytes(rig, true, {true}), o.quantizeTargets, &q));
    std::printf("quantized %d of %d targets (KHR_mesh_quantization, normalized SHORT); max error %.3g mesh units "
                "(tolerance %.3g); the others stay float\n",
                q.quantizedTargets, q.targets, q.maxError, static_cast<double>(o.quantizeTargets));
  } else {
    core::saveRig(rig, o.output, {o.sparseTargets});
  }
  std::printf("wrote %s: %d vertices, %d triangles, %d targets, %d controls, %d identity modes, jaw %s, %zu clips\n",
              o.output.c_str(), rig.nVertices(), rig.nTriangles(), rig.nTargets(), rig.nControls(),
              rig.identity.nModes(), rig.jaw.present ? "yes" : "no", rig.clips.size());
}

const RegisterCommand kImport{
    "import", "Import an OBJ folder (ICT-FaceKit), a glTF rig or a Live Link CSV clip into a .glb rig",
    [](CLI::App& sub) {
      auto o = std::make_shared<ImportOptions>();
      sub.add_option("input", o->input, "OBJ folder, rig.glb/.gltf, or clip.csv (with --rig)")->required();
      sub.add_option("-o,--output", o->output, "output rig (.glb or .gltf)")->required();
      sub.add_option("--rig", o->rig, "base rig when the input is a clip.csv");
      sub.add_option("--clip", o->clips, "clip to add: Live Link Face .csv or authored control tracks .json (repeatable)");
      sub.add_option("--drop-material", o->dropMaterials, "OBJ folder: leave out this material's faces (repeatable)");
      sub.add_option("--material-color", o->materialColors,
                     "OBJ folder: NAME=R,G,B replaces that material's colour (linear, 0..1; repeatable)");
      sub.add_option("--iris", o->irises,
                     "OBJ folder: NAME=R,G,B paints an iris (and a black pupil) on the front of eyeball material NAME");
      sub.add_option("--eye-left", o->eyeLeft,
                     "OBJ folder: SHELL[,MATERIAL...]: the left eyeball's materials (its centre is a sphere fit of "
                     "SHELL); with --eye-right the rig gets a head skin: neck and eye joints for head and eye turns");
      sub.add_option("--eye-right", o->eyeRight, "OBJ folder: SHELL[,MATERIAL...]: the right eyeball's materials");
      sub.add_flag("--no-identity", o->noIdentity, "leave out the identity modes");
      sub.add_flag("--sparse-targets", o->sparseTargets, "write morph targets as sparse accessors (lossless)");
      sub.add_option("--quantize-targets", o->quantizeTargets,
                     "with --sparse-targets: KHR_mesh_quantization (normalized SHORT) for each target whose deltas "
                     "lie in [-1, 1] and round within TOL mesh units (ICT, cm: 1e-4 = 1 um); others stay float")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--fit-jaw", o->fitJaw, "fit an LBS jaw to jawOpen/jawLeft/jawRight/jawForward (default for ICT)");
      sub.add_flag("--no-jaw-fit", o->noJawFit, "keep the jaw targets as plain blendshapes");
      sub.add_flag("--identities-as-targets", o->identitiesAsTargets,
                   "append the identity modes to B as primary targets (ICT: 57 + 100 = 157 columns; by default "
                   "they stay a separate identity basis, not part of B)");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      addReadLimitOptions(sub, o->limits);
      sub.callback([o] { runImport(*o); });
    }};

}  // namespace
}  // namespace fplay::app
