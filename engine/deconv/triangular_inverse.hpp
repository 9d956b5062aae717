// The inverse of a lower-triangular matrix, for the diagonal of SBL's B^-1 on a dense active
// set: diag(B^-1) = the squared column norms of L^-1 (B = L L^T). Eigen has no triangular
// inverse; solving L X = I with it runs a general triangular solve against m right-hand
// sides (m^3 flops, measured 2.4x the Cholesky's time at m = 126 and 7x at m = 200). The
// recursive block form below does m^3 / 3 in triangular-matrix products, the Cholesky's own
// speed, and agrees with the solve to rounding.
#pragma once

#include <Eigen/Dense>

namespace nlos {

// x holds a lower-triangular matrix (its strict upper triangle zero); on return, its inverse.
void invert_lower_triangular(Eigen::Ref<Eigen::MatrixXd> x);

}  // namespace nlos
