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
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/gltf_quantize.h"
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
  bool fitJaw = false, noJawFit = false, quiet = false, noIdentity = false, sparseTargets = false;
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

void addClip(core::Rig& rig, const std::string& csv) {
  const bool authored = core::fileExtension(csv) == ".json";
  core::Clip clip = authored ? core::loadClipJson(csv) : core::loadLiveLinkCsv(csv);
  if (clip.name.empty()) clip.name = std::filesystem::path(csv).stem().string();
  const core::ClipBinding binding = core::bindClip(clip, rig.rules);
  int mapped = 0;
  for (const auto& c : binding.controlsOfChannel) mapped += c.empty() ? 0 : 1;
  if (mapped == 0)
    throw InvalidInput(csv + ": no clip channel drives a control of rig \"" + rig.name + "\" (" +
                       std::to_string(clip.nChannels()) + " channels, " + std::to_string(rig.nControls()) +
                       " controls)");
  if (authored && !binding.unmapped.empty())  // authored tracks name controls: a typo is an error
    throw InvalidInput(csv + ": track(s) " + core::listNames(binding.unmapped) + " name no control of rig \"" +
                       rig.name + "\" (controls: " + core::listNames(rig.rules.controls) + ")");
  if (!binding.unmapped.empty()) {
    std::string names;
    for (size_t i = 0; i < binding.unmapped.size(); ++i) names += (i ? ", " : "") + binding.unmapped[i];
    std::fprintf(stderr, "facepack import: %s: %zu channel(s) drive no rig control: %s\n", csv.c_str(),
                 binding.unmapped.size(), names.c_str());
  }
  std::printf("clip \"%s\": %d keys, %.2f s, %d of %d channels mapped\n", clip.name.c_str(), clip.nKeys(),
              clip.duration(), mapped, clip.nChannels());
  // A rig's clips name rig controls (clip.h): one channel per driven control, in clip-channel order (a channel
  // driving a split control, e.g. CheekPuff -> cheekPuff_L/_R, becomes two channels with the same values).
  rig.clips.push_back(core::toControlClip(clip, binding, rig.rules));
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
    core::ObjFolderOptions objOptions{o.dropMaterials, {}, {}};
    for (const auto& mc : o.materialColors)
      objOptions.materialColors.push_back(parseNamedColor(mc, "--material-color"));
    for (const auto& ic : o.irises) objOptions.irises.push_back(parseNamedColor(ic, "--iris"));
    rig = fromFolder ? core::loadObjFolder(o.input, bar.callback(), objOptions)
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
      sub.add_flag("--no-identity", o->noIdentity, "leave out the identity modes");
      sub.add_flag("--sparse-targets", o->sparseTargets, "write morph targets as sparse accessors (lossless)");
      sub.add_option("--quantize-targets", o->quantizeTargets,
                     "with --sparse-targets: KHR_mesh_quantization (normalized SHORT) for each target whose deltas "
                     "lie in [-1, 1] and round within TOL mesh units (ICT, cm: 1e-4 = 1 um); others stay float")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--fit-jaw", o->fitJaw, "fit an LBS jaw to jawOpen/jawLeft/jawRight/jawForward (default for ICT)");
      sub.add_flag("--no-jaw-fit", o->noJawFit, "keep the jaw targets as plain blendshapes");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      addReadLimitOptions(sub, o->limits);
      sub.callback([o] { runImport(*o); });
    }};

}  // namespace
}  // namespace fplay::app
