# The simulation of Section VI: plant (83) (add the disturbance D w of (84) with the
# `D` key below), Δ = 0.8 s, N1 = 3, N2 = 2, τ̄ca = 1.56 s, the gain (87) on the
# extended state (86) z_k = [x(s_k); u_k .. u_{k-6}], ε = 1, γ = 0.05, x(0) = [3, -5].
plant:
  type: lti
  A: [[-1, 0.7], [-0.4, 0]]
  B: [[0], [0.02]]
  D: [[1], [2]]

sampling:
  period_s: 0.8
  N1: 3
  N2: 2
  tau_ca_nominal_s: 1.56

controller:
  design: gain
  gain: [[0.3067, 0.0245, 0.7148, -0.2276, 0.0289, -0.0016, 0, 0, 0]]

baseline:
  type: none

network:
  # (85): τsc(k) = 0.5, 2.0, 1.0, 0.7 s for k = 4m, 4m+1, 4m+2, 4m+3; x(s_{4m+1})
  # arrives after x(s_{4m+2}) and is rejected
  sensor_to_controller:
    delay: {model: pattern, values_s: [0.5, 2.0, 1.0, 0.7]}
    receiver: reject_stale
  # 1.56 s ≤ τca(k) ≤ 1.64 s: τ̄ca = 1.56 s and Δτ(k) in (0, 0.08] s
  controller_to_actuator:
    delay: {model: uniform, min_s: 1.56, max_s: 1.64}
    ordering: reject_stale

analysis:
  epsilon: 1.0
  gamma: 0.05

simulation:
  duration_s: 40
  seed: 1
  initial_state: [3, -5]
