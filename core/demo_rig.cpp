// demo_rig.cpp — the procedural demo rig (demo_rig.h): a stylized head, FACS-style primaries with ARKit-like
// names, in-betweens, correctives, an LBS jaw and an 8 s demo clip, all from analytic functions (no data files).
//
// [SECTION] Units and frame: centimetres; y up, +z out of the face, the character's left is +x (ARKit "Left").
// [SECTION] Mesh: a latitude-longitude ellipsoid (rings × columns + 2 pole vertices; the seam column at the back of
//           the head is duplicated so UVs do not wrap), lower face narrowed, facial features added as a height
//           field z += h(x, y) on the front. Mirror-symmetric in x by construction.
// [SECTION] Targets: each one is a displacement field δ(p) = φ(r(p))·(d + β·n̂(p) + π·(c - p)_xy), where
//           φ(r) = (1 - r²)³ for r < 1 and 0 beyond (compact, C²), r = the ellipsoidal distance to a centre c on the
//           surface with radii (rx, ry, rz), n̂ the outward direction. Right-side targets mirror the left ones.
//           In-between columns hold S_w0 - w0·B_c (the deviation from the linear path, rig_rules.h).
//           Correctives: for overlapping drivers i, k (, l): δ = a·(φ_i φ_k (φ_l)/max)·(n̂ - ½ (d̂_i + d̂_k)), i.e. new
//           geometry only where all drivers act.
// [SECTION] Jaw: hinge below the ears, skin weights smooth over the lower face; jawOpen's blendshape is only the
//           residual lip/cheek shaping on top of the rotation.
// [SECTION] Mouth and eyes: the shell is cut along the mouth line (the row of vertices nearest y = -4.6 between the
//           corners is duplicated; the copies bound the lower lip and take the jaw weight of the row below, the
//           originals that of the row above), so jawOpen opens a mouth; an almond-shaped hole is cut over each eye
//           socket (its triangles and the vertices only they use are dropped). Behind them sit rigid parts with no
//           blendshape deltas, appended after the shell: a dark red mouth cavity, upper teeth (jaw weight 0) and
//           lower teeth (jaw weight 1), and two eyeballs placed behind every rim vertex of their hole, white with a
//           brown iris and a black pupil painted on the front. Rig::colors gives every vertex its part's colour.
// Cost: O(V·T) to fill B plus O(V·P²) for the corrective overlap search (P = primaries + in-betweens).
#include "core/demo_rig.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.h"

namespace fplay::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

// [SECTION] Head shape ------------------------------------------------------------------------------------------
constexpr float kRx = 7.5f, kRy = 11.0f, kRz = 9.5f;  ///< base ellipsoid radii (cm)

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

float gauss(float a, float sa, float b, float sb) { return std::exp(-(a / sa) * (a / sa) - (b / sb) * (b / sb)); }

/// Lower-face narrowing factor on x.
float narrow(float y) { return 1.0f - 0.12f * smoothstep(-1.0f, -9.0f, y); }

/// Front-face mask on the base ellipsoid's z.
float frontMask(float zb) { return smoothstep(0.0f, 3.5f, zb); }

/// Facial features as a height field on the front (cm), at final (x, y).
float features(float x, float y) {
  const float ax = std::abs(x);
  float h = 0.0f;
  h += 1.9f * gauss(x, 1.0f, y + 1.0f, 1.3f) + 0.8f * gauss(x, 0.7f, y - 1.0f, 1.8f);  // nose tip + bridge
  h += 0.5f * gauss(ax - 1.2f, 0.6f, y + 1.8f, 0.5f);                                   // nostril wings
  h += 0.7f * gauss(x, 4.5f, y - 3.4f, 0.9f);                                           // brow ridge
  h += -1.0f * gauss(ax - 3.2f, 1.4f, y - 1.5f, 1.0f);                                  // eye sockets
  h += 0.5f * gauss(ax - 3.2f, 1.0f, y - 1.5f, 0.6f);                                   // closed-lid bulge
  h += 0.6f * gauss(ax - 4.2f, 1.4f, y + 0.8f, 1.2f);                                   // cheekbones
  h += 0.7f * gauss(x, 2.3f, y + 4.0f, 0.45f) + 0.8f * gauss(x, 2.0f, y + 5.2f, 0.5f);  // lips
  h += -0.25f * gauss(x, 2.6f, y + 4.6f, 0.3f);                                         // mouth line
  h += 1.0f * gauss(x, 2.2f, y + 8.2f, 1.3f);                                           // chin
  return h;
}

/// Surface point of the base-ellipsoid direction (θ from +y, φ from +z towards +x).
Eigen::Vector3f headPoint(double theta, double phi) {
  const float bx = static_cast<float>(kRx * std::sin(theta) * std::sin(phi));
  const float by = static_cast<float>(kRy * std::cos(theta));
  const float bz = static_cast<float>(kRz * std::sin(theta) * std::cos(phi));
  const float x = bx * narrow(by), y = by;
  return Eigen::Vector3f(x, y, bz + frontMask(bz) * features(x, y));
}

/// The front surface point with final coordinates (x, y) (the inverse of headPoint on the front).
Eigen::Vector3f frontPoint(float x, float y) {
  const float bx = x / narrow(y);
  const float q = 1.0f - (bx / kRx) * (bx / kRx) - (y / kRy) * (y / kRy);
  const float bz = kRz * std::sqrt(std::max(q, 0.0f));
  return Eigen::Vector3f(x, y, bz + frontMask(bz) * features(x, y));
}

// [SECTION] Target specs ----------------------------------------------------------------------------------------
/// One localized displacement field, written for the left side (+x); side = 'L' builds _L and a mirrored _R.
struct FieldSpec {
  const char* name;  ///< base name; "_L"/"_R" appended when side == 'L'
  char side;         ///< 'L' (pair) or 'C' (centre, built once)
  float cx, cy;      ///< centre on the front surface
  float rx, ry, rz;  ///< support radii (cm)
  float dx, dy, dz;  ///< displacement at the centre (cm)
  float bulge;       ///< along the outward direction (cm)
  float pinch;       ///< towards the centre in x/y (fraction)
};

// clang-format off
const FieldSpec kPrimaries[] = {
  // name              side  cx    cy     rx   ry   rz    dx     dy     dz    bulge pinch
  {"browDown",         'L', 2.8f, 3.8f,  2.4f, 1.3f, 3.0f, -0.25f, -0.6f, 0.1f, 0.1f, 0.0f},
  {"browInnerUp",      'L', 1.3f, 3.9f,  2.0f, 2.2f, 3.0f,  0.0f,  0.55f, 0.0f, 0.0f, 0.0f},
  {"browOuterUp",      'L', 4.3f, 3.8f,  2.0f, 2.0f, 3.0f,  0.0f,  0.5f, -0.1f, 0.0f, 0.0f},
  {"eyeBlink",         'L', 3.2f, 2.0f,  1.6f, 1.0f, 2.0f,  0.0f, -1.1f,  0.15f, 0.0f, 0.0f},
  {"eyeWide",          'L', 3.2f, 2.3f,  1.6f, 1.0f, 2.0f,  0.0f,  0.5f,  0.05f, 0.0f, 0.0f},
  {"eyeSquint",        'L', 3.2f, 0.6f,  1.8f, 0.9f, 2.0f,  0.0f,  0.45f, 0.1f, 0.1f, 0.0f},
  {"eyeLookUp",        'L', 3.2f, 1.5f,  1.2f, 1.2f, 2.0f,  0.0f,  0.25f, 0.0f, 0.0f, 0.0f},
  {"eyeLookDown",      'L', 3.2f, 1.5f,  1.2f, 1.2f, 2.0f,  0.0f, -0.25f, 0.0f, 0.0f, 0.0f},
  {"eyeLookIn",        'L', 3.2f, 1.5f,  1.2f, 1.2f, 2.0f, -0.25f, 0.0f,  0.0f, 0.0f, 0.0f},
  {"eyeLookOut",       'L', 3.2f, 1.5f,  1.2f, 1.2f, 2.0f,  0.25f, 0.0f,  0.0f, 0.0f, 0.0f},
  {"cheekPuff",        'L', 3.8f, -3.2f, 2.4f, 2.2f, 3.0f,  0.2f,  0.0f,  0.3f, 1.0f, 0.0f},
  {"cheekSquint",      'L', 4.0f, -0.5f, 2.0f, 1.4f, 3.0f,  0.0f,  0.5f,  0.2f, 0.0f, 0.0f},
  {"noseSneer",        'L', 1.0f, -0.5f, 1.2f, 1.6f, 2.5f,  0.1f,  0.45f, 0.1f, 0.0f, 0.0f},
  {"mouthSmile",       'L', 2.6f, -4.6f, 2.2f, 1.8f, 3.0f,  0.6f,  0.7f, -0.35f, 0.0f, 0.0f},
  {"mouthFrown",       'L', 2.6f, -4.8f, 2.0f, 1.8f, 3.0f,  0.1f, -0.6f,  0.0f, 0.0f, 0.0f},
  {"mouthDimple",      'L', 2.9f, -4.6f, 1.5f, 1.5f, 3.0f,  0.3f,  0.0f, -0.4f, 0.0f, 0.0f},
  {"mouthStretch",     'L', 2.6f, -5.0f, 2.2f, 2.0f, 3.0f,  0.5f, -0.4f,  0.0f, 0.0f, 0.0f},
  {"mouthPress",       'L', 1.4f, -4.6f, 1.6f, 1.0f, 2.5f,  0.0f,  0.0f, -0.25f, 0.0f, 0.0f},
  {"mouthUpperUp",     'L', 1.2f, -4.0f, 1.4f, 1.0f, 2.5f,  0.0f,  0.5f,  0.1f, 0.0f, 0.0f},
  {"mouthLowerDown",   'L', 1.2f, -5.3f, 1.4f, 1.0f, 2.5f,  0.0f, -0.5f,  0.1f, 0.0f, 0.0f},
  {"mouthFunnel",      'C', 0.0f, -4.6f, 2.4f, 1.6f, 3.0f,  0.0f,  0.0f,  0.6f, 0.0f, 0.2f},
  {"mouthPucker",      'C', 0.0f, -4.6f, 2.6f, 1.8f, 3.0f,  0.0f,  0.0f,  0.8f, 0.0f, 0.35f},
  {"mouthLeft",        'C', 0.0f, -4.6f, 3.0f, 1.8f, 3.0f,  0.7f,  0.0f,  0.0f, 0.0f, 0.0f},
  {"mouthRight",       'C', 0.0f, -4.6f, 3.0f, 1.8f, 3.0f, -0.7f,  0.0f,  0.0f, 0.0f, 0.0f},
  {"mouthClose",       'C', 0.0f, -5.4f, 2.6f, 1.4f, 3.0f,  0.0f,  0.5f,  0.05f, 0.0f, 0.0f},
  {"mouthRollLower",   'C', 0.0f, -5.2f, 2.2f, 0.8f, 2.5f,  0.0f,  0.2f, -0.35f, 0.0f, 0.0f},
  {"mouthRollUpper",   'C', 0.0f, -4.0f, 2.2f, 0.8f, 2.5f,  0.0f, -0.2f, -0.35f, 0.0f, 0.0f},
  {"mouthShrugLower",  'C', 0.0f, -6.2f, 2.4f, 1.6f, 3.0f,  0.0f,  0.4f,  0.2f, 0.0f, 0.0f},
  {"mouthShrugUpper",  'C', 0.0f, -3.6f, 2.2f, 1.0f, 2.5f,  0.0f,  0.3f,  0.15f, 0.0f, 0.0f},
  // Jaw: the rotation/translation is LBS (JawRig); these columns hold only the residual shaping.
  {"jawOpen",          'C', 0.0f, -5.0f, 3.5f, 2.5f, 3.5f,  0.0f, -0.2f, -0.15f, 0.0f, 0.1f},
  {"jawLeft",          'C', 0.0f, -6.5f, 3.5f, 2.5f, 3.5f,  0.1f,  0.0f,  0.0f, 0.0f, 0.0f},
  {"jawRight",         'C', 0.0f, -6.5f, 3.5f, 2.5f, 3.5f, -0.1f,  0.0f,  0.0f, 0.0f, 0.0f},
  {"jawForward",       'C', 0.0f, -6.5f, 3.5f, 2.5f, 3.5f,  0.0f,  0.0f,  0.15f, 0.0f, 0.0f},
};

/// In-betweens: the deviation S_w0 - w0·B_c of control `control` at w0.
struct InBetweenSpec {
  const char* control;
  float w0;
  FieldSpec field;  ///< name = the in-between target's name
};
const InBetweenSpec kInBetweens[] = {
  // The eyelid travels over the eyeball: at half-closed it sits forward of the straight path (an arc).
  {"eyeBlink_L", 0.5f,  {"eyeBlink_L_50",  'C',  3.2f, 2.0f,  1.6f, 1.0f, 2.0f, 0.0f,  0.1f,  0.35f, 0.0f, 0.0f}},
  {"eyeBlink_R", 0.5f,  {"eyeBlink_R_50",  'C', -3.2f, 2.0f,  1.6f, 1.0f, 2.0f, 0.0f,  0.1f,  0.35f, 0.0f, 0.0f}},
  // A smile first widens, then rises.
  {"mouthSmile_L", 0.5f, {"mouthSmile_L_50", 'C', 2.6f, -4.6f, 2.2f, 1.8f, 3.0f,  0.15f, -0.15f, 0.1f, 0.0f, 0.0f}},
  {"mouthSmile_R", 0.5f, {"mouthSmile_R_50", 'C', -2.6f, -4.6f, 2.2f, 1.8f, 3.0f, -0.15f, -0.15f, 0.1f, 0.0f, 0.0f}},
  {"jawOpen", 0.4f,      {"jawOpen_40",    'C',  0.0f, -5.0f, 3.5f, 2.5f, 3.5f, 0.0f,  0.0f,  0.15f, 0.0f, 0.0f}},
  {"mouthPucker", 0.5f,  {"mouthPucker_50", 'C', 0.0f, -4.6f, 2.6f, 1.8f, 3.0f, 0.0f,  0.05f, -0.2f, 0.0f, 0.0f}},
};
// clang-format on

/// Pairs of controls that never act together (no corrective between them).
bool opposite(const std::string& a, const std::string& b) {
  static const std::array<std::pair<const char*, const char*>, 6> kOpp = {{{"jawLeft", "jawRight"},
                                                                          {"mouthLeft", "mouthRight"},
                                                                          {"eyeLookUp", "eyeLookDown"},
                                                                          {"eyeLookIn", "eyeLookOut"},
                                                                          {"eyeBlink", "eyeWide"},
                                                                          {"mouthSmile", "mouthFrown"}}};
  auto base = [](const std::string& s) {
    if (s.size() > 2 && (s.compare(s.size() - 2, 2, "_L") == 0 || s.compare(s.size() - 2, 2, "_R") == 0))
      return s.substr(0, s.size() - 2);
    return s;
  };
  const std::string ba = base(a), bb = base(b);
  for (const auto& o : kOpp)
    if ((ba == o.first && bb == o.second) || (ba == o.second && bb == o.first)) return true;
  return false;
}

struct Field {
  std::string name;
  Eigen::Vector3f c, r, d;
  float bulge = 0, pinch = 0;
};

Field fieldOf(const FieldSpec& s, bool mirror, const std::string& name) {
  Field f;
  f.name = name;
  const float sx = mirror ? -1.0f : 1.0f;
  f.c = frontPoint(sx * s.cx, s.cy);
  f.r = Eigen::Vector3f(s.rx, s.ry, s.rz);
  f.d = Eigen::Vector3f(sx * s.dx, s.dy, s.dz);
  f.bulge = s.bulge;
  f.pinch = s.pinch;
  return f;
}

/// φ(r) = (1 - r²)³ inside the support ellipsoid, else 0.
float supportWeight(const Field& f, const Eigen::Vector3f& p) {
  const Eigen::Vector3f q = (p - f.c).cwiseQuotient(f.r);
  const float r2 = q.squaredNorm();
  if (r2 >= 1.0f) return 0.0f;
  const float u = 1.0f - r2;
  return u * u * u;
}

Eigen::Vector3f outward(const Eigen::Vector3f& p) {
  const float len = p.norm();
  return len > 0 ? Eigen::Vector3f(p / len) : Eigen::Vector3f::UnitZ();
}

/// Support of a field on the neutral: the vertices with φ > 0 (ascending) and their φ.
struct Support {
  std::vector<int> v;
  std::vector<float> phi;
};

Support supportOf(const Field& f, const Positions& n) {
  Support s;
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const float w = supportWeight(f, n.row(v).transpose());
    if (w > 0.0f) {
      s.v.push_back(static_cast<int>(v));
      s.phi.push_back(w);
    }
  }
  return s;
}

/// Σ φ_a φ_b over the common vertices (both lists ascending).
double supportDot(const Support& a, const Support& b) {
  double dot = 0.0;
  std::size_t i = 0, k = 0;
  while (i < a.v.size() && k < b.v.size()) {
    if (a.v[i] < b.v[k]) ++i;
    else if (a.v[i] > b.v[k]) ++k;
    else dot += static_cast<double>(a.phi[i++]) * b.phi[k++];
  }
  return dot;
}

/// The product of several supports (their intersection).
Support supportProduct(const std::vector<const Support*>& parts) {
  Support out = *parts[0];
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const Support& b = *parts[p];
    Support next;
    std::size_t i = 0, k = 0;
    while (i < out.v.size() && k < b.v.size()) {
      if (out.v[i] < b.v[k]) ++i;
      else if (out.v[i] > b.v[k]) ++k;
      else {
        next.v.push_back(out.v[i]);
        next.phi.push_back(out.phi[i++] * b.phi[k++]);
      }
    }
    out = std::move(next);
  }
  return out;
}

/// Writes field f into column j of B (zero elsewhere) on its support.
void fillField(const Field& f, const Support& s, const Positions& n, Eigen::MatrixXf& B, Eigen::Index j) {
  for (std::size_t i = 0; i < s.v.size(); ++i) {
    const int v = s.v[i];
    const Eigen::Vector3f p = n.row(v).transpose();
    Eigen::Vector3f toC = f.c - p;
    toC.z() = 0.0f;
    B.block<3, 1>(3 * static_cast<Eigen::Index>(v), j) = s.phi[i] * (f.d + f.bulge * outward(p) + f.pinch * toC);
  }
}


// [SECTION] Mouth, eyes and the rigid parts ----------------------------------------------------------------------
constexpr float kMouthY = -4.6f, kMouthHalfWidth = 2.1f;    ///< the mouth line and its corners (cm)
constexpr float kEyeX = 3.2f, kEyeY = 1.75f;                  ///< eye hole centre (left eye; the right mirrors it)
constexpr float kEyeHalfWidth = 1.15f, kEyeHalfHeight = 0.45f;
constexpr float kEyeballRadius = 1.5f;

const Eigen::Vector3f kSkin(0.80f, 0.60f, 0.50f), kSclera(0.90f, 0.90f, 0.88f), kIris(0.32f, 0.20f, 0.10f),
    kPupil(0.03f, 0.03f, 0.03f), kTeeth(0.92f, 0.90f, 0.82f), kCavity(0.35f, 0.05f, 0.07f);

bool inEyeHole(float x, float y) {
  const float u = (std::abs(x) - kEyeX) / kEyeHalfWidth, v = (y - kEyeY) / kEyeHalfHeight;
  return u * u + v * v < 1.0f;
}

/// The parts appended after the shell: positions, triangles (part-local indices), colours and jaw weights.
struct Parts {
  std::vector<Eigen::Vector3f> p, colour;
  std::vector<float> jaw;
  std::vector<Eigen::Vector3i> tri;
};

/// A closed latitude-longitude ellipsoid (two poles, columns wrapping), outward-wound. colourOf(unit direction).
template <class ColourOf>
void addEllipsoid(Parts& parts, const Eigen::Vector3f& c, const Eigen::Vector3f& r, int nLat, int nLon, float jaw,
                  ColourOf colourOf) {
  const int base = static_cast<int>(parts.p.size());
  auto add = [&](const Eigen::Vector3f& d) {
    parts.p.push_back(c + r.cwiseProduct(d));
    parts.colour.push_back(colourOf(d));
    parts.jaw.push_back(jaw);
  };
  for (int i = 0; i < nLat; ++i) {
    const double theta = kPi * (i + 1) / (nLat + 1);
    for (int j = 0; j < nLon; ++j) {
      const double phi = 2.0 * kPi * j / nLon;
      add(Eigen::Vector3f(static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)),
                          static_cast<float>(std::sin(theta) * std::cos(phi))));
    }
  }
  const int top = base + nLat * nLon, bottom = top + 1;
  add(Eigen::Vector3f::UnitY());
  add(-Eigen::Vector3f::UnitY());
  for (int i = 0; i + 1 < nLat; ++i)
    for (int j = 0; j < nLon; ++j) {
      const int j1 = (j + 1) % nLon;
      const int a = base + i * nLon + j, b = base + (i + 1) * nLon + j, cc = base + i * nLon + j1,
                d = base + (i + 1) * nLon + j1;
      parts.tri.emplace_back(a, b, cc);
      parts.tri.emplace_back(cc, b, d);
    }
  for (int j = 0; j < nLon; ++j) {
    const int j1 = (j + 1) % nLon;
    parts.tri.emplace_back(top, base + j, base + j1);
    parts.tri.emplace_back(bottom, base + (nLat - 1) * nLon + j1, base + (nLat - 1) * nLon + j);
  }
}

/// Keeps the triangles `keep` says to keep and the vertices they use (order kept), renumbering n, uv, triangles.
template <class Keep>
void dropTriangles(Rig& rig, Keep keep) {
  std::vector<int> kept;
  for (int f = 0; f < rig.nTriangles(); ++f)
    if (keep(f)) kept.push_back(f);
  std::vector<int> newIndex(rig.nVertices(), -1);
  for (int f : kept)
    for (int k = 0; k < 3; ++k) newIndex[rig.triangles(f, k)] = 0;
  int V = 0;
  for (int& i : newIndex)
    if (i == 0) i = V++;
  Positions n(V, 3);
  TexCoords uv(V, 2);
  for (int v = 0; v < rig.nVertices(); ++v)
    if (newIndex[v] >= 0) {
      n.row(newIndex[v]) = rig.n.row(v);
      uv.row(newIndex[v]) = rig.uv.row(v);
    }
  Triangles t(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f)
    for (int k = 0; k < 3; ++k) t(static_cast<Eigen::Index>(f), k) = newIndex[rig.triangles(kept[f], k)];
  rig.n = std::move(n);
  rig.uv = std::move(uv);
  rig.triangles = std::move(t);
}

// [SECTION] Demo clip -------------------------------------------------------------------------------------------
/// A smooth pulse: 0 outside [t0, t1], sin² rising to `peak` in the middle.
float pulse(double t, double t0, double t1, float peak) {
  if (t <= t0 || t >= t1) return 0.0f;
  const double s = std::sin(kPi * (t - t0) / (t1 - t0));
  return peak * static_cast<float>(s * s);
}

struct Cue {
  const char* control;
  double t0, t1;
  float peak;
};
// clang-format off
const Cue kCues[] = {
  {"eyeBlink_L", 0.5, 0.8, 1.0f},   {"eyeBlink_R", 0.5, 0.8, 1.0f},
  {"eyeBlink_L", 2.8, 3.1, 1.0f},   {"eyeBlink_R", 2.8, 3.1, 1.0f},
  {"eyeBlink_L", 5.1, 5.45, 1.0f},  {"eyeBlink_R", 5.1, 5.45, 1.0f},
  {"eyeBlink_L", 7.2, 7.5, 1.0f},   {"eyeBlink_R", 7.25, 7.55, 1.0f},
  {"browInnerUp_L", 1.0, 2.5, 0.8f}, {"browInnerUp_R", 1.0, 2.5, 0.8f},
  {"browOuterUp_L", 3.0, 4.2, 0.7f}, {"browOuterUp_R", 3.2, 4.2, 0.4f},
  {"browDown_L", 5.5, 6.9, 0.7f},   {"browDown_R", 5.5, 6.9, 0.7f},
  {"mouthSmile_L", 1.5, 4.0, 0.9f}, {"mouthSmile_R", 1.6, 4.0, 0.85f},
  {"cheekSquint_L", 2.0, 3.8, 0.6f}, {"cheekSquint_R", 2.0, 3.8, 0.6f},
  {"eyeSquint_L", 2.2, 3.6, 0.4f},  {"eyeSquint_R", 2.2, 3.6, 0.4f},
  {"mouthDimple_L", 2.4, 3.6, 0.3f},
  {"jawOpen", 4.0, 5.6, 0.8f},      {"jawForward", 4.5, 5.1, 0.3f},
  {"mouthFunnel", 4.3, 5.3, 0.5f},  {"mouthLowerDown_L", 4.2, 5.4, 0.4f}, {"mouthLowerDown_R", 4.2, 5.4, 0.4f},
  {"jawLeft", 6.0, 6.8, 0.5f},      {"jawRight", 6.8, 7.6, 0.5f},
  {"mouthPucker", 6.0, 7.0, 0.7f},  {"noseSneer_L", 5.6, 6.6, 0.5f}, {"noseSneer_R", 5.6, 6.6, 0.5f},
  {"mouthFrown_L", 5.5, 6.8, 0.5f}, {"mouthFrown_R", 5.5, 6.8, 0.5f},
  {"cheekPuff_L", 7.0, 7.9, 0.6f},  {"cheekPuff_R", 7.0, 7.9, 0.6f},
  {"eyeLookUp_L", 0.9, 1.8, 0.6f},  {"eyeLookUp_R", 0.9, 1.8, 0.6f},
  {"eyeLookOut_L", 4.6, 5.4, 0.5f}, {"eyeLookIn_R", 4.6, 5.4, 0.5f},
};
// clang-format on

Clip demoClip(const RigRules& rules) {
  Clip clip;
  clip.name = "demo";
  clip.interpolation = Interpolation::Linear;
  clip.channels = rules.controls;
  constexpr int kRate = 30, kKeys = 8 * kRate + 1;
  clip.times.resize(kKeys);
  clip.values = Eigen::MatrixXf::Zero(kKeys, rules.nControls());
  for (int k = 0; k < kKeys; ++k) clip.times[k] = static_cast<double>(k) / kRate;
  for (const Cue& cue : kCues) {
    const int c = static_cast<int>(std::find(rules.controls.begin(), rules.controls.end(), cue.control) -
                                   rules.controls.begin());
    FPLAY_ASSERT(c < rules.nControls(), std::string("demo clip cue names no control: ") + cue.control);
    for (int k = 0; k < kKeys; ++k) clip.values(k, c) += pulse(clip.times[k], cue.t0, cue.t1, cue.peak);
  }
  return clip;
}

}  // namespace

Rig makeDemoRig(const DemoRigOptions& options) {
  if (options.resolution != 0 && options.resolution != 1)
    throw InvalidInput("makeDemoRig: resolution: expected 0 (small, ~2k vertices) or 1 (>= 20k vertices), got " +
                       std::to_string(options.resolution));
  Rig rig;
  rig.name = options.resolution == 1 ? "demo" : "demo-small";
  rig.synthetic = true;

  // [SECTION] Mesh.
  const int nLat = options.resolution == 1 ? 150 : 44;   // interior rings
  const int nLon = options.resolution == 1 ? 150 : 46;   // columns (+1 duplicated seam column)
  const int cols = nLon + 1;
  const int V = nLat * cols + 2;
  const int top = nLat * cols, bottom = top + 1;
  rig.n.resize(V, 3);
  rig.uv.resize(V, 2);
  for (int i = 0; i < nLat; ++i) {
    const double theta = kPi * (i + 1) / (nLat + 1);
    for (int j = 0; j < cols; ++j) {
      // φ = -π at j = 0 and +π at j = nLon (the back seam), 0 at the front.
      const double phi = (j == nLon) ? kPi : -kPi + 2.0 * kPi * j / nLon;
      const int v = i * cols + j;
      rig.n.row(v) = headPoint(theta, phi).transpose();
      rig.uv.row(v) << static_cast<float>(j) / nLon, static_cast<float>(i + 1) / (nLat + 1);
    }
  }
  rig.n.row(top) = headPoint(0.0, 0.0).transpose();
  rig.n.row(bottom) = headPoint(kPi, 0.0).transpose();
  rig.uv.row(top) << 0.5f, 0.0f;
  rig.uv.row(bottom) << 0.5f, 1.0f;
  // Seam column: exactly the same positions as column 0 (φ = ±π).
  for (int i = 0; i < nLat; ++i) rig.n.row(i * cols + nLon) = rig.n.row(i * cols);

  const int F = 2 * (nLat - 1) * nLon + 2 * nLon;
  rig.triangles.resize(F, 3);
  int f = 0;
  for (int i = 0; i + 1 < nLat; ++i)
    for (int j = 0; j < nLon; ++j) {
      const int a = i * cols + j, b = (i + 1) * cols + j, c = i * cols + j + 1, d = (i + 1) * cols + j + 1;
      rig.triangles.row(f++) << a, b, c;  // counter-clockwise seen from outside
      rig.triangles.row(f++) << c, b, d;
    }
  for (int j = 0; j < nLon; ++j) {
    rig.triangles.row(f++) << top, j, j + 1;
    rig.triangles.row(f++) << bottom, (nLat - 1) * cols + j + 1, (nLat - 1) * cols + j;
  }
  FPLAY_ASSERT(f == F, "demo rig triangle count");

  // [SECTION] The mouth cut: row iCut between the corners gets a second copy of its interior vertices, used by the
  // band below it (the lower lip). Mouth, eyes and parts at resolution 1 only: the small rig stays a closed shell
  // for the tests built on it (picking, BVH ties, corrective choice).
  const bool features = options.resolution == 1;
  const int iCut = static_cast<int>(std::lround(std::acos(kMouthY / kRy) * (nLat + 1) / kPi)) - 1;
  std::vector<int> cutCopy(cols, -1);  // column → the copy's index
  {
    int next = V;
    for (int j = 0; j < cols; ++j) {
      const int v = iCut * cols + j;
      const bool front = rig.n(v, 2) > 0.0f;
      // interior: both neighbours inside the mouth's width too, so the corners stay shared
      auto inside = [&](int jj) { return jj >= 0 && jj < cols && std::abs(rig.n(iCut * cols + jj, 0)) < kMouthHalfWidth; };
      if (features && front && inside(j - 1) && inside(j) && inside(j + 1)) cutCopy[j] = next++;
    }
    const int added = next - V;
    rig.n.conservativeResize(next, 3);
    rig.uv.conservativeResize(next, 2);
    for (int j = 0; j < cols; ++j)
      if (cutCopy[j] >= 0) {
        rig.n.row(cutCopy[j]) = rig.n.row(iCut * cols + j);
        rig.uv.row(cutCopy[j]) = rig.uv.row(iCut * cols + j);
      }
    for (int j = 0; j < nLon; ++j) {  // the band (iCut, iCut + 1): its first two triangles of column j
      const int f0 = 2 * (iCut * nLon + j);
      for (int ff = f0; ff < f0 + 2; ++ff)
        for (int k = 0; k < 3; ++k) {
          const int v = rig.triangles(ff, k);
          if (v / cols == iCut && cutCopy[v % cols] >= 0) rig.triangles(ff, k) = cutCopy[v % cols];
        }
    }
    FPLAY_ASSERT(added > 0 || !features, "demo rig mouth cut");
  }
  // The jaw weight each cut vertex takes: the row above for the originals, the row below for the copies.
  std::vector<std::pair<int, int>> cutWeightFrom;  // (original vertex index before the eye holes, weight source)
  for (int j = 0; j < cols; ++j)
    if (cutCopy[j] >= 0) {
      cutWeightFrom.emplace_back(iCut * cols + j, (iCut - 1) * cols + j);
      cutWeightFrom.emplace_back(cutCopy[j], (iCut + 1) * cols + j);
    }
  // [SECTION] The eye holes (the cut's weight sources are renumbered with the vertices).
  {
    const Positions before = rig.n;
    auto keep = [&](int tri) {
      Eigen::Vector3f c = Eigen::Vector3f::Zero();
      for (int k = 0; k < 3; ++k) c += before.row(rig.triangles(tri, k)).transpose();
      c /= 3.0f;
      return !(features && c.z() > 0.0f && inEyeHole(c.x(), c.y()));
    };
    std::vector<int> used(rig.nVertices(), 0);
    for (int tri = 0; tri < rig.nTriangles(); ++tri)
      if (keep(tri))
        for (int k = 0; k < 3; ++k) used[rig.triangles(tri, k)] = 1;
    std::vector<int> renum(rig.nVertices(), -1);
    int next = 0;
    for (int v = 0; v < rig.nVertices(); ++v)
      if (used[v]) renum[v] = next++;
    dropTriangles(rig, keep);
    for (auto& [v, from] : cutWeightFrom) {
      v = renum[v];
      from = renum[from];
    }
  }
  const int shellV = rig.nVertices();

  // [SECTION] Primaries and in-betweens.
  std::vector<Field> fields;
  for (const FieldSpec& s : kPrimaries) {
    if (s.side == 'L') {
      fields.push_back(fieldOf(s, false, std::string(s.name) + "_L"));
      fields.push_back(fieldOf(s, true, std::string(s.name) + "_R"));
    } else {
      fields.push_back(fieldOf(s, false, s.name));
    }
  }
  const int nPrimaries = static_cast<int>(fields.size());
  for (const Field& fl : fields) {
    rig.rules.controls.push_back(fl.name);
    TargetRule r;
    r.kind = TargetKind::Primary;
    r.control = static_cast<int>(rig.rules.controls.size()) - 1;
    rig.rules.targets.push_back(r);
    rig.targetNames.push_back(fl.name);
  }
  for (const InBetweenSpec& ib : kInBetweens) {
    const Field fl = fieldOf(ib.field, false, ib.field.name);
    fields.push_back(fl);
    TargetRule r;
    r.kind = TargetKind::InBetween;
    r.control = static_cast<int>(std::find(rig.rules.controls.begin(), rig.rules.controls.end(), ib.control) -
                                 rig.rules.controls.begin());
    FPLAY_ASSERT(r.control < rig.rules.nControls(), "in-between names a control");
    r.w0 = ib.w0;
    rig.rules.targets.push_back(r);
    rig.targetNames.push_back(fl.name);
  }
  const int nBase = static_cast<int>(fields.size());

  // Supports φ of every base target (for the corrective overlap search).
  std::vector<Support> sup(nBase);
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < nBase; ++j) sup[j] = supportOf(fields[j], rig.n);

  // [SECTION] Correctives: pairs (and triples) of base targets whose supports overlap most, by the cosine
  // Σφ_aφ_b / (|φ_a||φ_b|).
  auto controlOf = [&](int t) { return rig.rules.targets[t].control; };
  auto eligible = [&](int a, int b) {
    return controlOf(a) != controlOf(b) &&
           !opposite(rig.rules.controls[controlOf(a)], rig.rules.controls[controlOf(b)]);
  };
  std::vector<double> norm2(nBase);
  for (int j = 0; j < nBase; ++j) norm2[j] = supportDot(sup[j], sup[j]);
  Eigen::MatrixXd cosine = Eigen::MatrixXd::Zero(nBase, nBase);
  for (int a = 0; a < nBase; ++a)
    for (int b = a + 1; b < nBase; ++b) {
      if (norm2[a] == 0 || norm2[b] == 0) continue;
      cosine(a, b) = cosine(b, a) = supportDot(sup[a], sup[b]) / std::sqrt(norm2[a] * norm2[b]);
    }
  struct Combo {
    std::vector<int> drivers;
    double score;
  };
  std::vector<Combo> pairs;
  for (int a = 0; a < nBase; ++a)
    for (int b = a + 1; b < nBase; ++b)
      if (eligible(a, b) && cosine(a, b) > 0.05) pairs.push_back({{a, b}, cosine(a, b)});
  auto byScore = [](const Combo& x, const Combo& y) {
    return x.score != y.score ? x.score > y.score : x.drivers < y.drivers;
  };
  std::sort(pairs.begin(), pairs.end(), byScore);
  if (pairs.size() > 110) pairs.resize(110);
  std::vector<Combo> triples;
  for (int a = 0; a < nPrimaries; ++a)
    for (int b = a + 1; b < nPrimaries; ++b) {
      if (!eligible(a, b) || cosine(a, b) < 0.3) continue;
      for (int c = b + 1; c < nPrimaries; ++c)
        if (eligible(a, c) && eligible(b, c) && cosine(a, c) >= 0.3 && cosine(b, c) >= 0.3)
          triples.push_back({{a, b, c}, std::min({cosine(a, b), cosine(a, c), cosine(b, c)})});
    }
  std::sort(triples.begin(), triples.end(), byScore);
  if (triples.size() > 20) triples.resize(20);
  std::vector<Combo> combos = pairs;
  combos.insert(combos.end(), triples.begin(), triples.end());

  const int nCorr = static_cast<int>(combos.size());
  const int T = nBase + nCorr;
  for (const Combo& cb : combos) {
    TargetRule r;
    r.kind = TargetKind::Corrective;
    r.drivers = cb.drivers;
    rig.rules.targets.push_back(r);
    std::string name;
    for (int d : cb.drivers) name += (name.empty() ? "" : "_") + rig.targetNames[d];
    rig.targetNames.push_back(name);
  }

  // [SECTION] B: base fields, then correctives δ = a·(Πφ / max Πφ)·(n̂ - ½ mean d̂), on their supports only.
  rig.B.setZero(3 * static_cast<Eigen::Index>(shellV), T);
#pragma omp parallel for schedule(dynamic)
  for (int j = 0; j < T; ++j) {
    if (j < nBase) {
      fillField(fields[j], sup[j], rig.n, rig.B, j);
      continue;
    }
    const Combo& cb = combos[j - nBase];
    std::vector<const Support*> parts;
    Eigen::Vector3f dsum = Eigen::Vector3f::Zero();
    for (int d : cb.drivers) {
      parts.push_back(&sup[d]);
      dsum += fields[d].d.normalized();
    }
    dsum /= static_cast<float>(cb.drivers.size());
    const Support prod = supportProduct(parts);
    const float peak = prod.phi.empty() ? 0.0f : *std::max_element(prod.phi.begin(), prod.phi.end());
    const float amp = cb.drivers.size() == 2 ? 0.3f : 0.2f;
    for (std::size_t i = 0; i < prod.v.size(); ++i) {
      const int v = prod.v[i];
      const Eigen::Vector3f p = rig.n.row(v).transpose();
      rig.B.block<3, 1>(3 * static_cast<Eigen::Index>(v), j) = amp * (prod.phi[i] / peak) * (outward(p) - 0.5f * dsum);
    }
  }

  // [SECTION] Jaw: hinge below the ears; skin weights fall off smoothly above the mouth line and behind the jaw.
  JawRig& jaw = rig.jaw;
  jaw.present = true;
  jaw.pivot = Eigen::Vector3f(0.0f, -2.5f, -0.5f);
  jaw.openAxis = Eigen::Vector3f::UnitX();   // +x rotation swings the chin down and back
  jaw.sideAxis = Eigen::Vector3f::UnitY();   // +y rotation moves the chin towards the character's left
  jaw.forwardDir = Eigen::Vector3f::UnitZ();
  jaw.openAngle = 0.30f;
  jaw.sideAngle = 0.10f;
  jaw.forwardDistance = 0.6f;
  jaw.openControl = rig.controlIndex("jawOpen");
  jaw.leftControl = rig.controlIndex("jawLeft");
  jaw.rightControl = rig.controlIndex("jawRight");
  jaw.forwardControl = rig.controlIndex("jawForward");
  jaw.skinWeights.resize(shellV);
  for (int v = 0; v < shellV; ++v) {
    const float x = rig.n(v, 0), y = rig.n(v, 1), z = rig.n(v, 2);
    const float ax = std::abs(x);
    // The band is narrow between the lips and widens towards the cheeks.
    const float yHi = -4.35f + 0.25f * ax, yLo = -4.95f - 0.25f * ax;
    jaw.skinWeights[v] = smoothstep(yHi, yLo, y) * smoothstep(-3.0f, 1.5f, z);
  }
  {
    const Eigen::VectorXf s0 = jaw.skinWeights;
    for (const auto& [v, from] : cutWeightFrom)
      if (v >= 0 && from >= 0) jaw.skinWeights[v] = s0[from];
  }

  // [SECTION] The rigid parts behind the mouth and the eyes (no deltas: B's rows stay 0).
  if (!features) {
    rig.clips.push_back(demoClip(rig.rules));
    return rig;
  }
  Parts parts;
  constexpr int partLat = 18, partLon = 28;  // parts exist at resolution 1 only (features)
  const float zMouth = frontPoint(0.0f, kMouthY).z();
  auto flat = [](const Eigen::Vector3f& colour) { return [colour](const Eigen::Vector3f&) { return colour; }; };
  addEllipsoid(parts, {0.0f, kMouthY - 0.2f, zMouth - 2.0f}, {2.2f, 1.5f, 1.6f}, partLat, partLon, 0.0f, flat(kCavity));
  addEllipsoid(parts, {0.0f, kMouthY + 0.3f, zMouth - 0.75f}, {1.5f, 0.3f, 0.3f}, partLat / 2 + 1, partLon, 0.0f,
               flat(kTeeth));
  addEllipsoid(parts, {0.0f, kMouthY - 0.35f, zMouth - 0.85f}, {1.35f, 0.28f, 0.3f}, partLat / 2 + 1, partLon, 1.0f,
               flat(kTeeth));
  for (float side : {1.0f, -1.0f}) {
    // behind every rim vertex of the hole: the centre's z is the lowest that keeps the sphere under the rim
    float cz = 1e30f;
    for (int v = 0; v < shellV; ++v) {
      const float dx = rig.n(v, 0) - side * kEyeX, dy = rig.n(v, 1) - kEyeY;
      const float u = dx / kEyeHalfWidth, w = dy / kEyeHalfHeight;
      if (rig.n(v, 2) <= 0.0f || u * u + w * w > 1.6f || dx * dx + dy * dy >= kEyeballRadius * kEyeballRadius) continue;
      cz = std::min(cz, rig.n(v, 2) - std::sqrt(kEyeballRadius * kEyeballRadius - dx * dx - dy * dy) - 0.03f);
    }
    FPLAY_ASSERT(cz < 1e29f, "demo rig eye hole rim");
    auto eyeColour = [](const Eigen::Vector3f& d) {
      const float front = d.z();  // cos of the angle from the view axis
      return front > 0.985f ? kPupil : front > 0.93f ? kIris : kSclera;
    };
    addEllipsoid(parts, {side * kEyeX, kEyeY, cz}, Eigen::Vector3f::Constant(kEyeballRadius), partLat, partLon, 0.0f,
                 eyeColour);
  }
  const int nPart = static_cast<int>(parts.p.size()), Vall = shellV + nPart;
  rig.n.conservativeResize(Vall, 3);
  rig.uv.conservativeResize(Vall, 2);
  rig.colors.resize(Vall, 3);
  rig.colors.topRows(shellV).rowwise() = kSkin.transpose();
  jaw.skinWeights.conservativeResize(Vall);
  for (int k = 0; k < nPart; ++k) {
    rig.n.row(shellV + k) = parts.p[k].transpose();
    rig.uv.row(shellV + k) << 0.0f, 0.0f;
    rig.colors.row(shellV + k) = parts.colour[k].transpose();
    jaw.skinWeights[shellV + k] = parts.jaw[k];
  }
  const Eigen::Index F0 = rig.triangles.rows();
  rig.triangles.conservativeResize(F0 + static_cast<Eigen::Index>(parts.tri.size()), 3);
  for (std::size_t t = 0; t < parts.tri.size(); ++t)
    rig.triangles.row(F0 + static_cast<Eigen::Index>(t)) = (parts.tri[t].array() + shellV).transpose();
  {
    Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(Vall), rig.B.cols());
    B.topRows(3 * static_cast<Eigen::Index>(shellV)) = rig.B;
    rig.B = std::move(B);
  }

  rig.clips.push_back(demoClip(rig.rules));
  return rig;
}

}  // namespace fplay::core
