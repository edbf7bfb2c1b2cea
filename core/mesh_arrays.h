// mesh_arrays.h — the row-major Eigen arrays a mesh is stored in (rig.h, jaw.h, the evaluators, the renderers):
// one row per vertex or triangle, so a V x 3 array is xyz-interleaved in memory (the row layout of B in rig.h).
#pragma once
#include <Eigen/Core>

namespace fplay::core {

using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;   ///< V x 3
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;     ///< F x 3 vertex indices
using TexCoords = Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor>;   ///< V x 2 (optional)
using Colors = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;      ///< V x 3 linear RGB in [0, 1] (optional)

}  // namespace fplay::core
