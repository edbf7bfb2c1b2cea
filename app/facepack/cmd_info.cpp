// cmd_info.cpp — `facepack info <rig> [--json]`: sizes, target kinds, density of B, jaw, identity and clips;
// `facepack info <blob.hss> [--json]`: header, options, fingerprint and the storage of each tree level.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "core/hss_blob.h"
#include "core/rig_io.h"
#include "core/text.h"

namespace fplay::app {
namespace {

struct InfoOptions {
  std::string input;
  bool json = false, quiet = false;
};

nlohmann::json rigInfo(const core::Rig& rig) {
  int primary = 0, inbetween = 0, corrective = 0;
  for (const auto& r : rig.rules.targets) {
    primary += r.kind == core::TargetKind::Primary;
    inbetween += r.kind == core::TargetKind::InBetween;
    corrective += r.kind == core::TargetKind::Corrective;
  }
  nlohmann::json j;
  j["name"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["vertices"] = rig.nVertices();
  j["triangles"] = rig.nTriangles();
  j["uv"] = rig.uv.rows() > 0;
  j["targets"] = {{"total", rig.nTargets()}, {"primary", primary}, {"inbetween", inbetween}, {"corrective", corrective}};
  j["controls"] = rig.nControls();
  j["density"] = core::blockDensity(rig.B);
  j["denseBytes"] = static_cast<std::uint64_t>(rig.B.rows()) * static_cast<std::uint64_t>(rig.B.cols()) * 4u;
  j["identityModes"] = rig.identity.nModes();
  nlohmann::json jaw = {{"present", rig.jaw.present}};
  if (rig.jaw.present) {
    const auto& J = rig.jaw;
    auto v3 = [](const Eigen::Vector3f& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
    jaw["pivot"] = v3(J.pivot);
    jaw["openAxis"] = v3(J.openAxis);
    jaw["openAngleDeg"] = J.openAngle * 57.29577951308232;
    jaw["sideAngleDeg"] = J.sideAngle * 57.29577951308232;
    jaw["forwardDistance"] = J.forwardDistance;
    int skinned = 0;
    for (Eigen::Index v = 0; v < J.skinWeights.size(); ++v) skinned += J.skinWeights[v] > 0.0f;
    jaw["skinnedVertices"] = skinned;
    jaw["fitted"] = J.fitRmsError >= 0.0f;
    if (J.fitRmsError >= 0.0f) {
      jaw["fitRmsError"] = J.fitRmsError;
      jaw["fitMaxError"] = J.fitMaxError;
    }
  }
  j["jaw"] = jaw;
  nlohmann::json clips = nlohmann::json::array();
  for (const auto& c : rig.clips)
    clips.push_back({{"name", c.name},
                     {"keys", c.nKeys()},
                     {"channels", c.nChannels()},
                     {"duration", c.duration()},
                     {"interpolation", core::enumName(core::kInterpolationNames, c.interpolation)}});
  j["clips"] = clips;
  nlohmann::json skin = {{"present", rig.skin.present()}};
  if (rig.skin.present()) {
    skin["name"] = rig.skin.name;
    skin["joints"] = rig.skin.nJoints();
    skin["nodes"] = rig.skin.nodes.size();
  }
  j["skin"] = skin;
  nlohmann::json skeletal = nlohmann::json::array();
  for (const auto& c : rig.skeletalClips)
    skeletal.push_back({{"name", c.name}, {"tracks", c.tracks.size()}, {"duration", c.endTime() - c.startTime()}});
  j["skeletalClips"] = skeletal;
  j["restPose"] = rig.restPose.size() > 0;
  nlohmann::json materials = nlohmann::json::array();
  std::vector<int> triangles(rig.surface.materials.size(), 0);
  for (const core::MaterialRange& r : rig.surface.ranges)
    if (r.material >= 0) triangles[static_cast<size_t>(r.material)] += r.nTriangles;
  for (size_t k = 0; k < rig.surface.materials.size(); ++k) {
    const core::Material& m = rig.surface.materials[k];
    nlohmann::json mj = {{"name", m.name},
                         {"baseColor", {m.baseColor(0), m.baseColor(1), m.baseColor(2), m.baseColor(3)}},
                         {"triangles", triangles[k]}};
    if (m.baseColorTexture >= 0) {
      const core::Texture& t = rig.surface.textures[static_cast<size_t>(m.baseColorTexture)];
      mj["baseColorTexture"] = {{"name", t.name}, {"mimeType", t.mimeType}, {"width", t.width}, {"height", t.height}};
    }
    materials.push_back(mj);
  }
  j["materials"] = materials;
  j["unused"] = rig.unused;
  return j;
}

/// `facepack info rig.hss`: the blob's header, options, rig fingerprint and where its storage goes per level.
void runBlobInfo(const InfoOptions& o) {
  const core::HssBlob b = core::loadHssBlob(o.input);  // validates everything (checksums, node table)
  const core::HssMatrix& H = b.H;
  const std::vector<core::HssLevelStats> st = core::levelStats(H);
  const double payload = static_cast<double>(H.storageBytes());
  const double dense = 4.0 * static_cast<double>(H.nRows) * static_cast<double>(H.nCols);
  const double file = static_cast<double>(std::filesystem::file_size(o.input));
  nlohmann::json j;
  j["version"] = b.version;
  j["rows"] = H.nRows;
  j["cols"] = H.nCols;
  j["fingerprint"] = {{"vertices", b.rig.nVertices}, {"targets", b.rig.nTargets}, {"hash", b.rig.hash}};
  j["tau"] = H.tau;
  j["global_tau"] = b.options.globalTau;  // 0 = off (format versions 1-3 never record one)
  j["banded"] = core::toString(b.options.banded);
  j["reorder"] = core::toString(b.options.reorder.method);
  j["weight_exponent"] = b.options.reorder.weightExponent;
  j["levels"] = H.nLevels() - 1;
  j["nodes"] = H.nodes.size();
  j["payload_bytes"] = H.storageBytes();
  j["file_bytes"] = static_cast<std::uint64_t>(file);
  j["dense_bytes"] = static_cast<std::uint64_t>(dense);
  nlohmann::json lv = nlohmann::json::array();
  for (const auto& s : st)
    lv.push_back({{"level", s.level}, {"nodes", s.nodes}, {"leaves", s.leaves}, {"leaves_without_columns", s.emptyLeaves},
                  {"avg_ku", s.avgKu}, {"avg_kv", s.avgKv}, {"D_floats", s.dFloats}, {"U_floats", s.uFloats},
                  {"V_floats", s.vFloats}, {"B_floats", s.bFloats}, {"banded_bases", s.bandedBases}});
  j["per_level"] = lv;
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("blob           %s (.hss version %u)\n", o.input.c_str(), b.version);
  std::printf("made for       V = %u vertices, T = %u targets, rig hash %016llx\n", b.rig.nVertices, b.rig.nTargets,
              static_cast<unsigned long long>(b.rig.hash));
  std::printf("options        tau %.1e%s, reorder %s (weight exponent %g), banded %s, %d levels, %zu nodes\n", H.tau,
              b.options.globalTau > 0 ? (", global tau " + core::describe(b.options.globalTau)).c_str() : "",
              core::toString(b.options.reorder.method).c_str(), b.options.reorder.weightExponent,
              core::toString(b.options.banded).c_str(), H.nLevels() - 1, H.nodes.size());
  std::printf("storage        %.2f MB = %.2f%% of dense %.2f MB (file %.2f MB with the node table)\n", payload / 1e6,
              100.0 * payload / dense, dense / 1e6, file / 1e6);
  std::printf("%5s %6s %7s %8s %8s %9s %9s %9s %9s %7s %7s\n", "level", "nodes", "leaves", "avg ku", "avg kv", "D MB",
              "U MB", "V MB", "B MB", "% blob", "banded");
  for (const auto& s : st)
    std::printf("%5d %6d %7d %8.1f %8.1f %9.3f %9.3f %9.3f %9.3f %6.1f%% %7d\n", s.level, s.nodes, s.leaves, s.avgKu,
                s.avgKv, 4e-6 * s.dFloats, 4e-6 * s.uFloats, 4e-6 * s.vFloats, 4e-6 * s.bFloats,
                100.0 * 4.0 * static_cast<double>(s.floats()) / payload, s.bandedBases);
  if (!st.empty() && st.back().emptyLeaves > 0)
    std::printf("(%d of %d leaves hold rows only: the tree is deeper than log2 T, docs/hss.md \"Tree\")\n",
                st.back().emptyLeaves, st.back().leaves);
}

void runInfo(const InfoOptions& o) {
  if (std::filesystem::path(o.input).extension() == ".hss") return runBlobInfo(o);
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.input, bar.callback());
  bar.finish();
  const nlohmann::json j = rigInfo(rig);
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("rig            %s%s\n", rig.name.c_str(), rig.synthetic ? " (synthetic: generated, not scanned)" : "");
  std::printf("vertices       %d\n", rig.nVertices());
  std::printf("triangles      %d\n", rig.nTriangles());
  std::printf("targets        %d (primary %d, in-between %d, corrective %d)\n", rig.nTargets(),
              j["targets"]["primary"].get<int>(), j["targets"]["inbetween"].get<int>(),
              j["targets"]["corrective"].get<int>());
  std::printf("controls       %d\n", rig.nControls());
  std::printf("density of B   %.1f%% of vertex-target pairs move\n", 100.0 * j["density"].get<double>());
  std::printf("dense B        %.2f MB (3V x T float32)\n", j["denseBytes"].get<double>() / 1e6);
  std::printf("identity modes %d\n", rig.identity.nModes());
  if (rig.jaw.present) {
    std::printf("jaw            pivot (%.3f, %.3f, %.3f), open %.2f deg, side %.2f deg, forward %.3f, %d skinned "
                "vertices\n",
                rig.jaw.pivot.x(), rig.jaw.pivot.y(), rig.jaw.pivot.z(), j["jaw"]["openAngleDeg"].get<double>(),
                j["jaw"]["sideAngleDeg"].get<double>(), rig.jaw.forwardDistance,
                j["jaw"]["skinnedVertices"].get<int>());
    if (rig.jaw.fitRmsError >= 0.0f)
      std::printf("jaw fit        residual RMS %.4f, max %.4f (mesh units)\n", rig.jaw.fitRmsError,
                  rig.jaw.fitMaxError);
  } else {
    std::printf("jaw            none\n");
  }
  std::printf("clips          %zu\n", rig.clips.size());
  for (const auto& c : rig.clips)
    std::printf("  %-24s %6d keys %4d channels %8.2f s  %s\n", c.name.c_str(), c.nKeys(), c.nChannels(),
                c.duration(), core::enumName(core::kInterpolationNames, c.interpolation));
  if (rig.skin.present())
    std::printf("skin           %s: %d joints, %zu nodes (LBS after the blendshapes; CPU only)\n",
                rig.skin.name.c_str(), rig.skin.nJoints(), rig.skin.nodes.size());
  if (!rig.skeletalClips.empty()) {
    std::printf("skeletal clips %zu\n", rig.skeletalClips.size());
    for (const auto& c : rig.skeletalClips)
      std::printf("  %-24s %6zu tracks %8.2f s\n", c.name.c_str(), c.tracks.size(), c.endTime() - c.startTime());
  }
  if (rig.restPose.size() > 0) std::printf("rest pose      the file's default weights\n");
  if (!rig.surface.empty()) {
    std::printf("materials      %zu over %zu triangle ranges, %zu textures\n", rig.surface.materials.size(),
                rig.surface.ranges.size(), rig.surface.textures.size());
    for (const core::Material& m : rig.surface.materials) {
      std::printf("  %-24s base colour (%.3f, %.3f, %.3f, %.3f)", m.name.c_str(), m.baseColor(0), m.baseColor(1),
                  m.baseColor(2), m.baseColor(3));
      if (m.baseColorTexture >= 0) {
        const core::Texture& t = rig.surface.textures[static_cast<size_t>(m.baseColorTexture)];
        std::printf(", texture %s %dx%d (%s)", t.name.c_str(), t.width, t.height, t.mimeType.c_str());
      }
      std::printf("\n");
    }
  }
  if (!rig.unused.empty()) {
    std::printf("not used       %zu (in the file, not played or drawn)\n", rig.unused.size());
    for (const auto& u : rig.unused) std::printf("  %s\n", u.c_str());
  }
}

const RegisterCommand kInfo{"info", "Describe a rig (sizes, target kinds, density of B, jaw, identity, clips) or a .hss blob (options, storage per level)",
                            [](CLI::App& sub) {
                              auto o = std::make_shared<InfoOptions>();
                              sub.add_option("rig", o->input, "rig (.glb/.gltf or OBJ folder) or .hss blob")->required();
                              sub.add_flag("--json", o->json, "machine-readable output");
                              sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
                              sub.callback([o] { runInfo(*o); });
                            }};

}  // namespace
}  // namespace fplay::app
