// The reduced-dimension alternative of Remark 4, (14)-(15):
//
//   z_k  = x̂_k + Σ_{j=0}^{N2-1} Abar^{-j-1} B1 u_{k-N2+j+1} + Σ_{j=0}^{N2} Abar^{-j-1} B2 u_{k-N2+j}   (14)
//   Bbar = Abar^{-N2} B1 + Abar^{-N2-1} B2,   z_{k+1} = Abar z_k + Bbar u_{k+1},   u_{k+1} = K_z z_k   (15)
//
// K_z is designed on the n-dimensional pair (Abar, Bbar); ExtendedGain rewrites
// u_{k+1} = K_z z_k as a gain on the extended state (50) so both designs share (42).
#pragma once

#include "control/extended_system.h"

namespace twin::control {

Matrix ReducedInputMatrix(const Discretization& disc, int N2);

Matrix ReducedToExtendedGain(const Discretization& disc, const ExtendedSystem& ext, const MatrixRef& Kz);

}  // namespace twin::control
