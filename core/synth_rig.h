// synth_rig.h — the paper-scale synthetic rig (`facepack synth`): real scanned-and-sculpted geometry (a base rig
// such as ICT-FaceKit's 57 expressions) grown to production size — >= 42,000 vertices, in-betweens, >= 600
// correctives with 2- and 3-way drivers — so HSS is benchmarked on a matrix shaped like the paper's Dumb /
// Dumber rigs (127,173 x 730). Every output is marked rig.synthetic = true. docs/synth.md explains each step.
//
// 1. Subdivision. Vertices moved by some base target (block norm > 1e-4 mesh units) form the face region; its
//    edges (both ends in the face region) are bisected longest first — each split inserts the midpoint m of
//    edge (a, b) and splits both incident triangles (a b c) → (a m c), (m b c), keeping orientation and a
//    conforming manifold mesh — until V >= minVertices. Per-vertex data of m (neutral, B rows, uv, jaw skin
//    weight) is the mean of a's and b's. Identity modes are dropped (they are not part of B).
// 2. Primaries: the base's Primary targets, interpolated as above (control = target, same names).
// 3. In-betweens (rig_rules.h): for primaries whose names match eye/blink/brow/squint/wide (eyelid-like),
//    jaw/mouth/lip/cheek/smile/funnel/pucker (rotation-like) — 1 to 3 keys w0 in (0,1) — the sculpted shape at
//    w0 follows a nonlinear path instead of the straight line n + w0 b:
//      S_w0(v) = w0 b_v + 4 w0 (1 − w0) κ ‖b_v‖ ν_v + sin(π w0) ε_v b_v
//    ν_v = the neutral normal made orthogonal to b_v (an arc bulging off the surface, as an eyelid sliding over
//    the eyeball or lips rolling over teeth), κ in [0.12, 0.3] per target, ε_v a smooth per-vertex lead/lag in
//    [−0.25, 0.25] (different parts of the shape arrive at different times). Column stored: S_w0 − w0 b.
// 4. Correctives for driver sets S (2- and 3-way; ~10% with an in-between driver), chosen among the pairs and
//    triples whose regions overlap most (overlap(i,j) = Σ_v min(a_iv, a_jv) / min(Σ a_i, Σ a_j), a = block
//    norms; antagonists such as eyeLookIn/eyeLookOut or jawLeft/jawRight are never combined). With the combined
//    shape P = n + D, D = Σ_{i∈S} s_i (s_i = driver i's shape at full weight) and the overlap mask
//      m_v = clamp( g_v / (0.5 max g), 0, 1 ),   g_v = (Π_{i∈S} a_iv / max a_i)^{1/|S|}
//    the corrective is new nonlinear geometry localized to the overlap:
//      c = m ⊙ [ (Λ(P) − P)                                 length preservation: 4 Jacobi passes restoring
//                                                             neutral edge lengths on the mask's vertices
//              + 0.5 (1 − A_v(P)/A_v(n)) ‖D_v‖ N_v(P)         bulge where skin compresses (area ratio)
//              + Σ_bumps α exp(−‖n_v − c‖² / r²) N_v(n) ]    2–4 sculpted bumps (seeded), r = 3–8 edge lengths
// Realism (options.realism; docs/synth.md, "Realism"):
//   smooth (default, the rig above): midpoint rows are exact means of their parents (36% of the default rig's
//     vertices) and correctives are functions of their drivers' shapes, so much of its local low rank comes from
//     the construction.
//   sculpted: no vertex is interpolated and no corrective is a function of its drivers' shapes. Every primary and
//     in-between column j gets its own fine sculpted detail, evaluated at every vertex (old and new):
//       b_jv += ρ ‖b̄_jv‖ Σ_{k<6} a_k sin(ω_k·n_v + φ_k) d_k,      ρ = 0.2, |ω_k| = 2π/λ_k, λ_k in [3, 10] edges
//     (b̄ = the column before detail; a_k, d_k, ω_k, φ_k seeded per column), and a corrective is its own sculpt:
//       c = m ⊙ [ Σ_strokes α_s exp(−‖n_v − c_s‖²/r_s²) (cos θ_s N_v + sin θ_s t_s)      3–6 brush strokes
//               + ρ_c ‖D_v‖ Σ_{k<6} a_k sin(ω_k·n_v + φ_k) d_k ]                         wrinkles, ρ_c = 0.15
//     with the same overlap mask m (correctives live where their drivers overlap), α_s = (0.05–0.15) max ‖D‖ on
//     the mask, r_s = 2–6 edges, t_s a seeded tangent; only m and the scale ‖D_v‖ come from the drivers.
// Deterministic for (base, options): seeded per column and per corrective, parallel over them (OpenMP).
// Cost: O(V log V) subdivision + O(V · T0²) driver scoring + Σ_correctives O(support) (+ O(V) per column for
// sculpted detail); ~10–30 s for the default size on 2 cores.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

enum class SynthRealism { Smooth, Sculpted };
/// The one name table of SynthRealism (`facepack synth --realism`).
inline constexpr EnumName<SynthRealism> kSynthRealismNames[] = {{SynthRealism::Smooth, "smooth"},
                                                                {SynthRealism::Sculpted, "sculpted"}};

struct SynthOptions {
  int minVertices = 42000;   ///< >= base vertex count (else the base is kept as is), <= 4,000,000
  int correctives = 600;     ///< >= 0; fewer when the base has fewer distinct overlapping driver sets
  unsigned seed = 1;
  SynthRealism realism = SynthRealism::Smooth;
};

struct SynthStats {
  int baseVertices = 0, vertices = 0, triangles = 0;
  int primaries = 0, inBetweens = 0, correctives = 0, twoWay = 0, threeWay = 0, inBetweenDriven = 0;
};

/// Longest-edge bisection restricted to vertices with splittable[v] != 0 (both ends of an edge), until
/// n.rows() >= minVertices or no splittable edge is left. parents[i] = the edge (a, b) whose midpoint is vertex
/// V0 + i (a, b may themselves be new vertices with a smaller index). Only manifold edges (1 or 2 incident
/// triangles) are split.
struct Subdivision {
  Positions n;
  Triangles triangles;
  std::vector<std::array<int, 2>> parents;
};
Subdivision subdivideLongestEdges(const Positions& n, const Triangles& triangles, const std::vector<char>& splittable,
                                  int minVertices);

/// Extends per-vertex rows to the subdivided mesh: X has `stride` rows per vertex (3 for B, 1 for skin weights)
/// for the V0 original vertices; the result has stride rows for every vertex, midpoints = mean of parents.
Eigen::MatrixXf interpolateRows(const Eigen::MatrixXf& X, int stride, const Subdivision& s);

/// Builds the synthetic rig from `base` (its Primary targets; a rig with none → InvalidInput). Progress stages:
/// "synth: subdivide", "synth: in-betweens", "synth: correctives".
Rig makeSynthRig(const Rig& base, const SynthOptions& options = SynthOptions(), const Progress& progress = Progress(),
                 SynthStats* stats = nullptr);

}  // namespace fplay::core
