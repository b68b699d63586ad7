# Benchmark of the Section VII bench with ground-truth sensing (no camera): fast, for
# quick comparisons and delay sweeps. `twin bench scenes/bench_nipvss_fast.yaml`.
# Same bench as nipvss.yaml; the sensor adds the bench's 15-16 ms of processing and a
# little measurement noise, and a random force on the pendulum excites the loop.
plant:
  type: cart_pendulum
  # Table I's pendulum, a uniform rod of 0.109 kg and 0.5 m (assets/rig/nipvss.yaml);
  # the predictor is designed on (90) built from it (lmg/J = 29.427, ml/J = 2.9997),
  # which reproduces (93)-(94)
  bodies: {file: ../assets/rig/nipvss.yaml}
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
  source: ground_truth
  # the bench's image processing D(t) in [0.015, 0.016] s (Section VII-B)
  processing_delay: {model: uniform, min_s: 0.015, max_s: 0.016}
  noise_std: [0.0002, 0.0005, 0.01, 0.03]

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
  # the real pipeline's steady-clock time (median ~0.6 ms here) plus a fixed 14.5 ms
  # for the bench's slower hardware, whose image processing took 15-16 ms (VII-B);
  # {mode: model, delay: {...}} makes runs reproducible
  compute_time: {mode: measured, scale: 1, offset_s: 0.0145}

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
  seeds: 20
  first_seed: 1
  controllers: [predictor, lqr, nonpredictive, lqr_predicted]
  # τsc scaled (τca too with actuator: true), the predictor redesigned for each bound
  sweep:
    axes:
      - {key: delay_scale, values: [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 16], actuator: false}
    duration_s: 10
