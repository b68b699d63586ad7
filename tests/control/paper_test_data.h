// The paper's plants and printed gains, used by several control tests.
#pragma once

#include <cmath>

#include "control/design.h"

namespace twin::control::testing {

// (90) with x = [α, θ, α', θ']; the default is Table I (m = 0.109 kg, l = 0.25 m,
// J = 0.009083 kg m², g = 9.81 m/s²), the model behind (93)-(94).
constexpr double kTableILmgOverJ = 0.25 * 0.109 * 9.81 / 0.009083;
constexpr double kTableIMlOverJ = 0.25 * 0.109 / 0.009083;
inline PlantModel NipvssModel(double lmg_over_J = kTableILmgOverJ, double ml_over_J = kTableIMlOverJ) {
  return CartPendulumModel(lmg_over_J, ml_over_J);
}

// Section VII-B: Δ = 0.02 s, N1 = 2, N2 = 1, τ̄ca = 0, z = [x, u_k .. u_{k-3}] (92).
inline DesignSpec NipvssSpec() {
  DesignSpec s;
  s.plant = NipvssModel();
  s.sampling = {0.02, 2, 1, 0.0, true};
  s.controller.method = GainMethod::kPoles;
  for (double r : {1.6, 1.7, 3.0, 19.0, 35.0, 36.0, 37.0, 38.0})
    s.controller.poles.emplace_back(std::exp(-r * 0.02), 0.0);
  return s;
}

// Section VI: plant (83), Δ = 0.8 s, N1 = 3, N2 = 2, τ̄ca = 1.56 s, gain (87).
inline DesignSpec Section6Spec() {
  DesignSpec s;
  s.plant.A = Matrix(2, 2);
  s.plant.A << -1, 0.7, -0.4, 0;
  s.plant.B = Matrix(2, 1);
  s.plant.B << 0, 0.02;
  s.sampling = {0.8, 3, 2, 1.56, false};
  s.controller.method = GainMethod::kGain;
  s.controller.gain = Matrix(1, 9);
  s.controller.gain << 0.3067, 0.0245, 0.7148, -0.2276, 0.0289, -0.0016, 0, 0, 0;
  s.analysis = {1.0, 0.05};
  return s;
}

}  // namespace twin::control::testing
