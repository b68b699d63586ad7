# Beyond the paper: the predictor, LQR and the nonpredictive controller on the bench with
# the camera in the loop (scenes/bench_nipvss.yaml), one change at a time: (a) encoders in
# place of the camera, (b) the controller's velocities (difference, low-pass, Kalman),
# (c) the predictor's gain by DLQR and H∞ on the extended state in place of (42)'s
# poles, (d) jamming, deception and replay on the sensor-to-controller link at two
# strengths or forms each, and its values quantized to 8, 10 and 12 bits. 4 seeds of common random
# numbers; the indices normalized to LQR at each point, and each point's delay margin.
# `twin bench scenes/studies/beyond.yaml --out study_beyond` (scenes/studies/README.md
# reports it).
plant:
  type: cart_pendulum
  # Table I's pendulum, a uniform rod of 0.109 kg and 0.5 m (assets/rig/nipvss.yaml);
  # the predictor is designed on (90) built from it (lmg/J = 29.427, ml/J = 2.9997),
  # which reproduces (93)-(94)
  bodies: {file: ../../assets/rig/nipvss.yaml}
  gravity_mps2: 9.81
  rail_half_length_m: 0.5

sampling:
  period_s: 0.02
  N1: 2
  N2: 1
  tau_ca_nominal_s: 0.0
  short_tail: true   # Remark 9: z_k = [x; u_k .. u_{k-3}] as (92)

controller:
  design: poles
  # {e^{-1.6Δ}, e^{-1.7Δ}, e^{-3Δ}, e^{-19Δ}, e^{-35Δ}, e^{-36Δ}, e^{-37Δ}, e^{-38Δ}}
  poles_s: [-1.6, -1.7, -3, -19, -35, -36, -37, -38]

baseline:
  type: lqr
  # (96) comes from [37], designed on the Googol model θ'' = 29.4 θ + 3 u: with these
  # rounded coefficients the CARE gain matches (96) to its 4 printed decimals
  model: {lmg_over_J: 29.4, ml_over_J: 3.0}
  Q: [50, 230, 0, 0]
  R: [50]

network:
  # Section VII-B: both transmissions bounded in (0, 0.007] s; the 15-16 ms of image
  # processing are added by the sensing side
  sensor_to_controller:
    delay: {model: uniform, min_s: 0.0, max_s: 0.007}
    receiver: reject_stale
  controller_to_actuator:
    delay: {model: uniform, min_s: 0.0, max_s: 0.007}
    ordering: reject_stale

actuator:
  lag_s: 0.0           # the servo follows the commanded acceleration at once
  max_accel_mps2: 30
  max_speed_mps: 3.0

sensing:
  source: vision       # the camera in the loop; ground_truth skips camera and estimator
  # with ground_truth: the bench's image processing D(t) in [0.015, 0.016] s (Section VII-B)
  processing_delay: {model: uniform, min_s: 0.015, max_s: 0.016}

camera:
  model: acA640-120gm  # 659×494 mono8, 5.6 µm pixels
  focal_length_mm: 4.0
  position_m: [0.0, 0.2, 1.45]   # facing the rail plane: full travel and upright rod in view
  look_at_m: [0.0, 0.2, 0.0]
  exposure_s: 0.003
  subframes: 4                   # motion blur over the exposure
  readout_s: 0.001
  link_rate_bps: 1.0e9           # GigE: 2.6 ms for a frame
  f_number: 2.8
  lens_transmission: 0.9
  # EMVA 1288 sensor model; values for the Sony ICX618 CCD, provisional until the
  # camera's own EMVA 1288 data sheet replaces them
  sensor:
    noise: true
    quantum_efficiency: 0.3      # near 780 nm
    full_well_e: 23000
    dark_noise_e: 39             # temporal dark noise, rms
    dark_current_e_s: 300
    dsnu_e: 10                   # typical of interline CCDs
    prnu: 0.005
    gain_dn_per_e: 0.178         # the full well fills the 12-bit ADC
    black_level_dn: 32           # 12-bit DN: 2 DN in Mono8
    pattern_seed: 1              # one physical camera

light:
  # in the camera's band; fills ~85 % of the full well with a white surface at 3 ms, f/2.8
  irradiance_w_m2: 6.1
  wavelength_nm: 780

vision:
  canny_low: 30
  canny_high: 90
  hough_threshold: 30
  roi_margin_rad: 0.35
  # what `twin calibrate scenes/nipvss.yaml --out assets/calibration/acA640-120gm_4mm.yaml`
  # measured from 24 rendered checkerboard views: the estimator knows only this file
  calibration: {file: ../../assets/calibration/acA640-120gm_4mm.yaml}
  # the real pipeline's steady-clock time (median ~0.6 ms here) plus a fixed 14.5 ms
  # for the bench's slower hardware, whose image processing took 15-16 ms (VII-B);
  # {mode: model, delay: {...}} makes runs reproducible
  compute_time: {mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}

disturbance:
  force: {type: random, amplitude_N: 0.05, hold_s: 0.02}

analysis:
  epsilon: 1.0
  gamma: 0.05

simulation:
  duration_s: 30
  seed: 1
  initial_state: [0, 0.05, 0, 0]
  physics_rate_hz: 1000

bench:
  seeds: 4
  first_seed: 1
  controllers: [predictor, lqr, nonpredictive]
  sweep:
    mode: one_at_a_time
    axes:
      # (a) the reference sensor: a 600-line pivot encoder and a 250 000 counts/m cart one
      - {key: sensing.source, values: [vision, encoder]}
      # (b) the controller's α', θ': the camera's own, the backward difference of the
      # positions, it low-passed, or the controller's Kalman filter of the positions
      # (vision and source: the nominal scene in 10 s runs)
      - {key: sensing.velocity, values: [source, difference, filtered, kalman]}
      # (c) the gain K of (42) and the nonpredictive controller: DLQR and H∞ on z_k
      - key: controller
        values:
          - "{design: dlqr, Q: [1, 10, 0, 0, 0, 0, 0, 0], R: [1]}"
          - "{design: hinf, Q: [1, 10, 0, 0, 0, 0, 0, 0], R: [1], gamma_factor: 1.1}"
      # (d) denial of service: 100 ms and 300 ms of each second jammed
      - key: network.sensor_to_controller.jamming
        values: ["{period_s: 1, duty: 0.1}", "{period_s: 1, duty: 0.3}"]
      # (d) deception: the cart position biased by 1 cm and 5 cm from 2 s on
      - key: network.sensor_to_controller.deception
        values: ["{entries: [0], bias: [0.01], start_s: 2}", "{entries: [0], bias: [0.05], start_s: 2}"]
      # (d) replay: 1 s recorded from 2 s, sent again from 5 s with its time stamps, beside
      # the genuine stream or in its place
      - key: network.sensor_to_controller.replay
        values:
          - "{record_start_s: 2, record_s: 1, replay_start_s: 5, block_genuine: false}"
          - "{record_start_s: 2, record_s: 1, replay_start_s: 5, block_genuine: true}"
      # (d) every value quantized over α ±0.5 m, θ ±0.8 rad, α' ±3 m/s, θ' ±10 rad/s
      - key: network.sensor_to_controller.quantizer
        values:
          - "{type: uniform, bits: 8, min: [-0.5, -0.8, -3, -10], max: [0.5, 0.8, 3, 10]}"
          - "{type: uniform, bits: 10, min: [-0.5, -0.8, -3, -10], max: [0.5, 0.8, 3, 10]}"
          - "{type: uniform, bits: 12, min: [-0.5, -0.8, -3, -10], max: [0.5, 0.8, 3, 10]}"
    duration_s: 10
  # each point's delay margin: the largest scale of τsc a seed survives for 10 s
  margin: {key: delay_scale, lo: 1, hi: 16, tolerance: 0.25, duration_s: 10, at_sweep_points: true}
