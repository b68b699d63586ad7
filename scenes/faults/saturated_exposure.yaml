# Fault scene: the camera in the loop with a saturating exposure: 9 ms under 7.2 W/m², so
# white collects three full wells and the wall saturates; the cart stays below it.
# Run by tests/engine/fault_scenes_test.cpp, which checks the run's status and counters
# against its samples.csv.
plant: {type: cart_pendulum}
sampling: {period_s: 0.02, N1: 2, N2: 1, tau_ca_nominal_s: 0.0, short_tail: true}
controller: {design: poles, poles_s: [-1.6, -1.7, -3, -19, -35, -36, -37, -38]}
baseline: {type: lqr, model: {lmg_over_J: 29.4, ml_over_J: 3.0}, Q: [50, 230, 0, 0], R: [50]}
network:
  sensor_to_controller: {delay: {model: uniform, min_s: 0.0, max_s: 0.007}}
  controller_to_actuator: {delay: {model: uniform, min_s: 0.0, max_s: 0.007}}
sensing: {source: vision}
camera: {exposure_s: 0.009}
light: {irradiance_w_m2: 7.2}
vision: {compute_time: {mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}}
simulation: {duration_s: 10, seed: 3, initial_state: [0, 0.05, 0, 0]}
