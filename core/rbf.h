// rbf.h — biharmonic radial basis function interpolation in R³ (Carr et al. 2001, "Reconstruction and
// representation of 3D objects with radial basis functions"), the interpolant behind the jaw solve (jaw_rbf.h,
// paper 4.2):
//
//   s(q) = Σ_i λ_i φ(‖q − q_i‖) + c_0 + Σ_d c_d ⟨q − q̄, e_d⟩,     φ(r) = r  (the biharmonic kernel in 3D)
//
//   [ Φ   P ] [λ]   [y]      Φ_ij = ‖q_i − q_j‖ (K x K), P = [1, ⟨q_i − q̄, e_d⟩] (K x (1 + D))
//   [ Pᵀ  0 ] [c] = [0]      one right-hand side per output column
//
// e_d are the principal directions of the centres with singular value > 1e-6 of the largest (D <= 3): samples on
// a curve or surface (a jaw with one or two moving parameters) keep a solvable system, and the linear part never
// extrapolates along a direction the samples do not span. The system is solved in double with full-pivot LU.
// s interpolates: s(q_i) = y_i to rounding. Cost: fit O(K³), evaluate O(K m).
#pragma once
#include <Eigen/Core>

namespace fplay::core {

class BiharmonicRbf {
 public:
  BiharmonicRbf() = default;
  /// centres: K x 3 (K >= 1, distinct, finite), values: K x m (finite). InvalidInput naming the row otherwise.
  BiharmonicRbf(const Eigen::MatrixX3d& centres, const Eigen::MatrixXd& values);

  /// s(q): m values.
  Eigen::VectorXd evaluate(const Eigen::Vector3d& q) const;

  int nCentres() const { return static_cast<int>(centres_.rows()); }
  int nOutputs() const { return static_cast<int>(lambda_.cols()); }
  const Eigen::MatrixX3d& centres() const { return centres_; }
  int polynomialDimensions() const { return static_cast<int>(axes_.cols()); }  ///< D

 private:
  Eigen::MatrixX3d centres_;
  Eigen::MatrixXd lambda_;     ///< K x m
  Eigen::MatrixXd poly_;       ///< (1 + D) x m
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes_;  ///< 3 x D
};

}  // namespace fplay::core
