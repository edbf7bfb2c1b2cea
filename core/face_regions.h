// face_regions.h — partition of a face's vertices into the four regions of the paper's Table 1 local-PCA
// baseline: eyes, nose, mouth and the remainder ("rest"), derived from which targets move each vertex.
//
// Target class from its name (case-insensitive keyword match; when keywords of several classes occur, the one
// occurring earliest in the name wins, so "eyeBlink_L+jawOpen" is an eyes target):
//   eyes   eye, brow, blink, squint, wide, pupil
//   nose   nose, sneer
//   mouth  mouth, jaw, lip, cheek, puff, smile, frown, pucker, funnel, dimple, press, roll, shrug, stretch, tongue
//   none   anything else (moves vertices but votes for no region)
// Vertex v's motion toward class c, relative to each target's own peak (so a class with many targets, such as
// mouth with its correctives, does not swallow the nose):
//   m_c(v) = max_{targets j of class c} a_jv / max_u a_ju,   a_jv = ‖B(3v..3v+2, j)‖ (entries a_jv <= eps ignored)
// region(v) = argmax_{c ∈ {eyes, nose, mouth}} m_c(v) (ties: eyes < nose < mouth order), or Rest when no
// classified target moves v by more than eps (including vertices moved by no target at all).
// Cost O(3V·T).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace fplay::core {

enum class FaceRegion { Eyes = 0, Nose = 1, Mouth = 2, Rest = 3 };
constexpr int kFaceRegionCount = 4;

/// "eyes", "nose", "mouth", "rest".
std::string toString(FaceRegion r);

/// Class of a target from its name (Rest = no keyword).
FaceRegion targetRegion(const std::string& targetName);

/// V region indices (FaceRegion as int). B: 3V x T; targetNames: T names (else InvalidInput). eps >= 0.
std::vector<int> faceRegions(const Eigen::MatrixXf& B, const std::vector<std::string>& targetNames,
                             float eps = 1e-6f);

}  // namespace fplay::core
