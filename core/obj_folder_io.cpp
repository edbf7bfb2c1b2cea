// obj_folder_io.cpp — a Rig from a folder of same-topology OBJs (layout and conventions: obj_folder_io.h).
#include "core/obj_folder_io.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <istream>
#include <streambuf>

#include "core/confined_path.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/text.h"

namespace fplay::core {
namespace {

namespace fs = std::filesystem;

/// One parsed OBJ. Errors are stored (not thrown) so the parse can run inside an OpenMP loop.
struct ObjData {
  std::vector<float> v;        ///< 3 per vertex
  std::vector<float> vt;       ///< 2 per texcoord
  std::vector<int> faceSizes;  ///< corners per face
  std::vector<int> vidx, tidx; ///< per corner
  std::vector<int> faceMaterial;           ///< per face: index into materials, -1 = none
  std::vector<std::string> materialNames;  ///< the .mtl's materials
  std::vector<Eigen::Vector3f> materialKd; ///< their diffuse colours (Kd)
  std::string error;           ///< non-empty on failure (FileError message)
  std::string invalid;         ///< non-empty on bad content (InvalidInput message)
};

/// An istream over bytes in memory (no copy; tinyobjloader reads it with sbumpc).
struct MemoryBuf : std::streambuf {
  explicit MemoryBuf(std::vector<std::uint8_t>& b) {
    char* p = reinterpret_cast<char*>(b.data());
    setg(p, p, p + b.size());
  }
};

/// `mtllib` references: read from inside the OBJ's folder only (the neutral's materials become vertex colours); a
/// reference that leaves it (absolute, "..", a symlink out, a FIFO or device) is refused like a glTF uri
/// (confined_path.h).
struct ConfinedMaterials : tinyobj::MaterialReader {
  std::string folder, objPath, refusal;
  bool operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* matMap, std::string* warn, std::string* err) override {
    std::string mtl;
    try {
      mtl = confinedPath(folder, matId, objPath + ": mtllib");
    } catch (const FileError& e) {
      if (refusal.empty()) refusal = e.what();
      return true;
    }
    // The neutral's materials give the rig's vertex colours; a missing or unreadable .mtl is only a warning (no
    // colours), as in tinyobjloader's own reader.
    std::vector<std::uint8_t> bytes;
    try {
      bytes = readFileBytes(mtl);
    } catch (const FileError& e) {
      if (warn) *warn += std::string(e.what()) + "\n";
      return true;
    }
    MemoryBuf buf(bytes);
    std::istream in(&buf);
    tinyobj::LoadMtl(matMap, materials, &in, warn, err);
    return true;
  }
};

/// The first `v` line whose coordinates are not plain numbers (tinyobjloader reads "nan", "inf" or "1x" as 0 without
/// a word): its line number and text, or 0.
std::pair<std::size_t, std::string> badVertexLine(const std::vector<std::uint8_t>& b) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < b.size();) {
    std::size_t e = i;
    while (e < b.size() && b[e] != '\n') ++e;
    std::size_t k = i;
    while (k < e && (b[k] == ' ' || b[k] == '\t')) ++k;
    if (k + 1 < e && b[k] == 'v' && (b[k + 1] == ' ' || b[k + 1] == '\t')) {
      for (std::size_t c = k + 2; c < e; ++c) {
        const char ch = static_cast<char>(b[c]);
        const bool ok = (ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '+' || ch == 'e' || ch == 'E' ||
                        ch == ' ' || ch == '\t' || ch == '\r';
        if (!ok) {
          std::string text(reinterpret_cast<const char*>(b.data()) + k, std::min<std::size_t>(e - k, 80));
          while (!text.empty() && text.back() == '\r') text.pop_back();
          return {line, text};
        }
      }
    }
    i = e + 1;
    ++line;
  }
  return {0, {}};
}

void parseObj(const std::string& path, bool topology, ObjData& out) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = readFileBytes(path);  // regular files only, never blocks
  } catch (const FileError& e) {
    out.error = e.what();
    return;
  }
  if (const auto [line, text] = badVertexLine(bytes); line > 0) {
    out.invalid = path + ": line " + std::to_string(line) + ": expected finite numeric coordinates, got " + quoted(text);
    return;
  }
  ConfinedMaterials materials;
  materials.folder = std::filesystem::path(path).parent_path().string();
  if (materials.folder.empty()) materials.folder = ".";
  materials.objPath = path;
  MemoryBuf buf(bytes);
  std::istream in(&buf);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> mats;
  std::string warn, err;
  const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &in, &materials, false, false);
  if (!materials.refusal.empty()) {
    out.error = materials.refusal;
    return;
  }
  if (!parsed) {
    std::string e = err;
    while (!e.empty() && (e.back() == '\n' || e.back() == '\r')) e.pop_back();
    out.error = path + ": cannot parse OBJ: " + (e.empty() ? std::string("unknown error") : e);
    return;
  }
  out.v.assign(attrib.vertices.begin(), attrib.vertices.end());
  for (size_t i = 0; i < out.v.size(); ++i)
    if (!std::isfinite(out.v[i])) {
      out.invalid = path + ": vertex " + std::to_string(i / 3) + ": expected finite coordinates, got " +
                    describe(out.v[i]);
      return;
    }
  if (!topology) return;
  out.vt.assign(attrib.texcoords.begin(), attrib.texcoords.end());
  for (const auto& mat : mats) {
    out.materialNames.push_back(mat.name);
    out.materialKd.emplace_back(mat.diffuse[0], mat.diffuse[1], mat.diffuse[2]);
  }
  const int nMat = static_cast<int>(out.materialNames.size());
  std::size_t corners = 0;
  for (const auto& shape : shapes) {
    const auto& mesh = shape.mesh;
    for (unsigned char fv : mesh.num_face_vertices) {
      out.faceSizes.push_back(fv);
      corners += fv;
    }
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
      const int id = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      out.faceMaterial.push_back(id >= 0 && id < nMat ? id : -1);
    }
    for (const auto& idx : mesh.indices) {
      out.vidx.push_back(idx.vertex_index);
      out.tidx.push_back(idx.texcoord_index);
    }
  }
  // tinyobjloader counts a face's corners in 8 bits: a face of 256 or more wraps, and the counts no longer add up
  if (corners != out.vidx.size())
    out.invalid = path + ": faces list " + std::to_string(out.vidx.size()) + " corners, but their corner counts add " +
                  "up to " + std::to_string(corners) + ": expected faces of at most 255 corners";
}

/// Vertex colours from the neutral's materials (each vertex takes the Kd of the first kept face that uses it), and
/// options.dropMaterials: their triangles go, and so do the vertices no kept triangle uses (rows of n, uv, B, I).
void applyMaterials(Rig& rig, const ObjData& n0, const std::vector<int>& triMaterial, const ObjFolderOptions& options,
                    const std::string& neutralPath, std::vector<std::vector<int>>* groups) {
  const Eigen::Index V = rig.nVertices(), F = rig.nTriangles();
  auto materialIndex = [&](const std::string& name, const char* what) {
    const auto it = std::find(n0.materialNames.begin(), n0.materialNames.end(), name);
    if (it == n0.materialNames.end())
      throw InvalidInput(neutralPath + ": " + what + " " + quoted(name) + ": no such material (materials: " +
                         listNames(n0.materialNames, 40) + ")");
    return static_cast<size_t>(it - n0.materialNames.begin());
  };
  std::vector<bool> dropMat(n0.materialNames.size(), false);
  for (const auto& name : options.dropMaterials) dropMat[materialIndex(name, "drop material")] = true;
  std::vector<Eigen::Vector3f> kd = n0.materialKd;
  for (size_t m = 0; m < kd.size(); ++m)
    if (!kd[m].allFinite())  // before any ordered comparison (clamp): NaN would raise FE_INVALID
      throw InvalidInput(neutralPath + ": material " + quoted(n0.materialNames[m]) + ": Kd: expected finite values");
  for (const auto& [name, rgb] : options.materialColors) {
    if (!rgb.allFinite()) throw InvalidInput("material colour " + quoted(name) + ": expected finite values");
    kd[materialIndex(name, "material colour")] = rgb;
  }
  auto dropped = [&](Eigen::Index t) {
    const int m = triMaterial[static_cast<size_t>(t)];
    return m >= 0 && dropMat[static_cast<size_t>(m)];
  };
  // Colours: only when every face has a material.
  const bool allMaterial = !n0.materialNames.empty() &&
                           std::all_of(triMaterial.begin(), triMaterial.end(), [](int m) { return m >= 0; });
  std::vector<int> vertexMaterial(static_cast<size_t>(V), -1);
  std::vector<bool> used(static_cast<size_t>(V), false), usedAtAll(static_cast<size_t>(V), false);
  for (Eigen::Index t = 0; t < F; ++t)
    for (int c = 0; c < 3; ++c) {
      const size_t v = static_cast<size_t>(rig.triangles(t, c));
      usedAtAll[v] = true;
      if (dropped(t)) continue;
      used[v] = true;
      if (vertexMaterial[v] < 0) vertexMaterial[v] = triMaterial[static_cast<size_t>(t)];
    }
  if (allMaterial) {
    rig.colors.resize(V, 3);
    for (Eigen::Index v = 0; v < V; ++v) {
      const int m = vertexMaterial[static_cast<size_t>(v)];
      const Eigen::Vector3f col = m >= 0 ? kd[static_cast<size_t>(m)] : Eigen::Vector3f::Ones();
      for (int c = 0; c < 3; ++c) rig.colors(v, c) = std::clamp(col[c], 0.0f, 1.0f);
    }
  }
  for (const auto& [name, iris] : options.irises) {
    if (!iris.allFinite()) throw InvalidInput("iris " + quoted(name) + ": expected finite values");
    const int m = static_cast<int>(materialIndex(name, "iris"));
    if (!allMaterial) break;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int count = 0;
    for (Eigen::Index v = 0; v < V; ++v)
      if (vertexMaterial[static_cast<size_t>(v)] == m) {
        c += rig.n.row(v).transpose().cast<double>();
        ++count;
      }
    if (count == 0) continue;
    c /= count;
    const double cosIris = std::cos(30.0 * M_PI / 180.0), cosPupil = std::cos(11.0 * M_PI / 180.0);
    for (Eigen::Index v = 0; v < V; ++v) {
      if (vertexMaterial[static_cast<size_t>(v)] != m) continue;
      const Eigen::Vector3d d = rig.n.row(v).transpose().cast<double>() - c;
      const double len = d.norm();
      if (!(len > 0.0)) continue;
      const double cosAngle = d.z() / len;
      if (cosAngle > cosPupil)
        rig.colors.row(v).setZero();
      else if (cosAngle > cosIris)
        for (int k = 0; k < 3; ++k) rig.colors(v, k) = std::clamp(iris[k], 0.0f, 1.0f);
    }
  }
  std::vector<int> groupOf(n0.materialNames.size(), -1);
  for (size_t g = 0; g < options.groupMaterials.size(); ++g)
    groupOf[materialIndex(options.groupMaterials[g], "group material")] = static_cast<int>(g);
  if (groups) groups->assign(options.groupMaterials.size(), {});
  auto fillGroups = [&](const std::vector<int>& newIndex) {
    if (!groups) return;
    for (Eigen::Index v = 0; v < V; ++v) {
      const int m = vertexMaterial[static_cast<size_t>(v)];
      const int g = m >= 0 ? groupOf[static_cast<size_t>(m)] : -1;
      const int nv = newIndex.empty() ? static_cast<int>(v) : newIndex[static_cast<size_t>(v)];
      if (g >= 0 && nv >= 0) (*groups)[static_cast<size_t>(g)].push_back(nv);
    }
  };
  if (options.dropMaterials.empty()) {
    fillGroups({});
    return;
  }
  // Keep a vertex that a kept triangle uses, or that no triangle used in the first place.
  std::vector<int> newIndex(static_cast<size_t>(V), -1);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index v = 0; v < V; ++v)
    if (used[static_cast<size_t>(v)] || !usedAtAll[static_cast<size_t>(v)]) {
      newIndex[static_cast<size_t>(v)] = static_cast<int>(keep.size());
      keep.push_back(v);
    }
  fillGroups(newIndex);
  const Eigen::Index K = static_cast<Eigen::Index>(keep.size());
  auto gatherRows = [&](auto& m) {
    std::decay_t<decltype(m)> out(K, m.cols());
    for (Eigen::Index i = 0; i < K; ++i) out.row(i) = m.row(keep[static_cast<size_t>(i)]);
    m = std::move(out);
  };
  auto gatherXyz = [&](Eigen::MatrixXf& m) {  // 3V rows, xyz interleaved
    Eigen::MatrixXf out(3 * K, m.cols());
    for (Eigen::Index i = 0; i < K; ++i) out.middleRows(3 * i, 3) = m.middleRows(3 * keep[static_cast<size_t>(i)], 3);
    m = std::move(out);
  };
  gatherRows(rig.n);
  if (rig.uv.rows() != 0) gatherRows(rig.uv);
  if (rig.colors.rows() != 0) gatherRows(rig.colors);
  gatherXyz(rig.B);
  gatherXyz(rig.identity.I);
  Triangles tris(F, 3);
  Eigen::Index nt = 0;
  for (Eigen::Index t = 0; t < F; ++t) {
    if (dropped(t)) continue;
    for (int c = 0; c < 3; ++c) tris(nt, c) = newIndex[static_cast<size_t>(rig.triangles(t, c))];
    ++nt;
  }
  rig.triangles = tris.topRows(nt);
}

}  // namespace

bool isIctFolder(const std::string& dir) { return fs::exists(fs::path(dir) / "generic_neutral_mesh.obj"); }

Rig loadObjFolder(const std::string& dir, const Progress& progress, const ObjFolderOptions& options,
                  std::vector<std::vector<int>>* groups) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw FileError(dir + ": expected a folder of OBJ files, not found or not a folder");
  std::vector<std::string> objs;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_regular_file() && toLower(e.path().extension().string()) == ".obj") objs.push_back(e.path().filename().string());
  if (objs.empty()) throw FileError(dir + ": expected OBJ files in the folder, found none");

  // ---- neutral / targets / identities ----
  std::string neutral;
  for (const char* n : {"generic_neutral_mesh.obj", "neutral.obj"})
    if (std::find(objs.begin(), objs.end(), n) != objs.end() && neutral.empty()) neutral = n;
  if (neutral.empty()) {
    std::vector<std::string> cands;
    for (const auto& o : objs)
      if (toLower(o).find("neutral") != std::string::npos) cands.push_back(o);
    if (cands.size() != 1)
      throw FileError(dir + ": expected one neutral OBJ (generic_neutral_mesh.obj, neutral.obj or a name containing "
                            "\"neutral\"), found " + std::to_string(cands.size()));
    neutral = cands[0];
  }
  std::vector<std::string> targets, identities;
  for (const auto& o : objs) {
    if (o == neutral) continue;
    const std::string l = toLower(o);
    const bool isIdentity = l.rfind("identity", 0) == 0 && l.size() > 12 &&
                            std::all_of(l.begin() + 8, l.end() - 4, [](unsigned char c) { return std::isdigit(c); });
    (isIdentity ? identities : targets).push_back(o);
  }
  std::sort(targets.begin(), targets.end(), [](const std::string& a, const std::string& b) {
    const std::string la = toLower(a), lb = toLower(b);
    return la != lb ? la < lb : a < b;
  });
  std::sort(identities.begin(), identities.end(), [](const std::string& a, const std::string& b) {
    // by number, compared as digit strings (any length; "identity007" = 7): no stol, no overflow
    auto digits = [](const std::string& s) {
      std::string d = s.substr(8, s.size() - 12);
      const std::size_t nz = d.find_first_not_of('0');
      return nz == std::string::npos ? std::string() : d.substr(nz);
    };
    const std::string da = digits(a), db = digits(b);
    if (da.size() != db.size()) return da.size() < db.size();
    return da != db ? da < db : a < b;
  });

  // ---- parse all in parallel ----
  std::vector<std::string> files;
  files.push_back(neutral);
  files.insert(files.end(), targets.begin(), targets.end());
  files.insert(files.end(), identities.begin(), identities.end());
  const int nFiles = static_cast<int>(files.size());
  std::vector<ObjData> data(files.size());
  std::atomic<int> done{0};
  const std::string stage = "import OBJ folder";
  report(progress, stage, 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < nFiles; ++i) {
    parseObj((root / files[static_cast<size_t>(i)]).string(), i == 0, data[static_cast<size_t>(i)]);
    const int d = ++done;
#pragma omp critical(fplay_obj_progress)
    report(progress, stage, 0.95 * d / nFiles);
  }
  for (int i = 0; i < nFiles; ++i) {
    if (!data[static_cast<size_t>(i)].error.empty()) throw FileError(data[static_cast<size_t>(i)].error);
    if (!data[static_cast<size_t>(i)].invalid.empty()) throw InvalidInput(data[static_cast<size_t>(i)].invalid);
  }

  // ---- neutral topology ----
  const ObjData& n0 = data[0];
  const std::string neutralPath = (root / neutral).string();
  const Eigen::Index V = static_cast<Eigen::Index>(n0.v.size() / 3);
  if (V == 0) throw FileError(neutralPath + ": expected vertices, found none");
  Rig rig;
  rig.name = isIctFolder(dir) ? "ICT-FaceKit" : root.filename().string();
  if (rig.name.empty()) rig.name = root.parent_path().filename().string();
  rig.n.resize(V, 3);
  std::memcpy(rig.n.data(), n0.v.data(), n0.v.size() * sizeof(float));
  std::vector<int> tris;
  std::vector<int> triMaterial;  // per triangle: the face's material, -1 = none
  size_t corner = 0;
  for (size_t f = 0; f < n0.faceSizes.size(); ++f) {
    const int k = n0.faceSizes[f];
    for (int c = 0; c < k; ++c) {
      const int vi = n0.vidx[corner + static_cast<size_t>(c)];
      if (vi < 0 || vi >= V)
        throw FileError(neutralPath + ": face " + std::to_string(f) + ": vertex index " + std::to_string(vi + 1) +
                        " out of range [1, " + std::to_string(V) + "]");
    }
    for (int c = 1; c + 1 < k; ++c) {
      tris.push_back(n0.vidx[corner]);
      tris.push_back(n0.vidx[corner + static_cast<size_t>(c)]);
      tris.push_back(n0.vidx[corner + static_cast<size_t>(c) + 1]);
      triMaterial.push_back(n0.faceMaterial[f]);
    }
    corner += static_cast<size_t>(k);
  }
  rig.triangles.resize(static_cast<Eigen::Index>(tris.size() / 3), 3);
  if (!tris.empty()) std::memcpy(rig.triangles.data(), tris.data(), tris.size() * sizeof(int));

  // UVs: one per vertex when every corner of the vertex agrees.
  if (!n0.vt.empty()) {
    std::vector<int> tOf(static_cast<size_t>(V), -1);
    bool ok = true;
    const size_t nT = n0.vt.size() / 2;
    for (size_t c = 0; c < n0.vidx.size() && ok; ++c) {
      const int v = n0.vidx[c], t = n0.tidx[c];
      if (t < 0 || static_cast<size_t>(t) >= nT) {
        ok = false;
        break;
      }
      int& cur = tOf[static_cast<size_t>(v)];
      if (cur < 0) {
        cur = t;
      } else if (cur != t && (n0.vt[2 * static_cast<size_t>(cur)] != n0.vt[2 * static_cast<size_t>(t)] ||
                              n0.vt[2 * static_cast<size_t>(cur) + 1] != n0.vt[2 * static_cast<size_t>(t) + 1])) {
        ok = false;
      }
    }
    if (ok && std::all_of(tOf.begin(), tOf.end(), [](int t) { return t >= 0; })) {
      rig.uv.resize(V, 2);
      for (Eigen::Index v = 0; v < V; ++v) {
        rig.uv(v, 0) = n0.vt[2 * static_cast<size_t>(tOf[static_cast<size_t>(v)])];
        rig.uv(v, 1) = n0.vt[2 * static_cast<size_t>(tOf[static_cast<size_t>(v)]) + 1];
      }
    }
  }

  // ---- deltas ----
  auto deltas = [&](size_t fileIndex, float* dst) {
    const ObjData& d = data[fileIndex];
    const Eigen::Index nv = static_cast<Eigen::Index>(d.v.size() / 3);
    if (nv != V)
      throw FileError((root / files[fileIndex]).string() + ": expected " + std::to_string(V) + " vertices (as " +
                      neutral + "), got " + std::to_string(nv));
    for (size_t i = 0; i < d.v.size(); ++i) dst[i] = d.v[i] - n0.v[i];
  };
  const Eigen::Index T = static_cast<Eigen::Index>(targets.size());
  rig.B.resize(3 * V, T);
  for (Eigen::Index j = 0; j < T; ++j) {
    deltas(1 + static_cast<size_t>(j), rig.B.col(j).data());
    const std::string& f = targets[static_cast<size_t>(j)];
    rig.targetNames.push_back(f.substr(0, f.size() - 4));
  }
  const Eigen::Index K = static_cast<Eigen::Index>(identities.size());
  rig.identity.I.resize(3 * V, K);
  for (Eigen::Index k = 0; k < K; ++k) {
    deltas(1 + static_cast<size_t>(T + k), rig.identity.I.col(k).data());
    const std::string& f = identities[static_cast<size_t>(k)];
    rig.identity.names.push_back(f.substr(0, f.size() - 4));
  }
  rig.rules = allPrimaryRules(rig.targetNames);
  applyMaterials(rig, n0, triMaterial, options, neutralPath, groups);
  rig.validate(dir);
  report(progress, stage, 1.0);
  return rig;
}

}  // namespace fplay::core
