# What-if study: how each model ingredient moves the Section VII indices and the delay
# margin of the predictor, the nonpredictive controller and LQR, one key at a time
# from the bench with ground-truth sensing (scenes/bench_nipvss_fast.yaml), 10 seeds
# of common random numbers, each point also searched for its delay margin.
# `twin bench scenes/studies/ingredients.yaml --out study_ingredients`
# (scenes/studies/README.md reports it).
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
  seeds: 10
  first_seed: 1
  controllers: [predictor, lqr, nonpredictive]
  sweep:
    mode: one_at_a_time
    duration_s: 30
    axes:
      # friction at the pivot: Coulomb torque (N m) and viscous (N m s/rad)
      - {key: plant.pivot_coulomb_Nm, values: [0.001, 0.003, 0.01]}
      - {key: plant.pivot_friction_Nms_per_rad, values: [0.0005, 0.002, 0.005]}
      # rail friction against the stiff servo, and against a drive limited to 5 N
      - {key: plant.rail_coulomb_N, values: [2]}
      - {key: actuator.max_force_N, values: [5]}
      # design-model error: the controllers designed on lmg/J, ml/J × factor
      - {key: plant.design_lmg_over_J_factor, values: [0.9, 0.97, 1.03, 1.1]}
      - {key: plant.design_ml_over_J_factor, values: [0.9, 1.1]}
      # the velocities the controller uses (the camera's are differences)
      - {key: sensing.velocity, values: [difference, filtered]}
      # disturbance: the random force on the pendulum (nominal 0.05 N)
      - {key: disturbance.force.amplitude_N, values: [0, 0.1]}
      # the same 0.05 N as a band-limited (Gauss-Markov) force of 1 and 10 Hz
      - key: disturbance.force
        values: ["{type: band_limited, amplitude_N: 0.05, bandwidth_hz: 1}", "{type: band_limited, amplitude_N: 0.05, bandwidth_hz: 10}"]
      # extra sensor delay: the processing time D(t) (nominal 15-16 ms)
      - key: sensing.processing_delay
        values: ["{model: uniform, min_s: 0.005, max_s: 0.006}", "{model: uniform, min_s: 0.025, max_s: 0.026}"]
      # actuator lag of the servo drive, s
      - {key: actuator.lag_s, values: [0.005, 0.01, 0.02]}
      # the predictor's gain by dlqr on z_k (8 states) instead of the poles: LQR's own
      # weights with a 10× cheaper input, 10× the weight on θ, and 4× on α with 10× on θ
      - key: controller
        values:
          - "{design: dlqr, Q: [50, 230, 0, 0, 0, 0, 0, 0], R: [5]}"
          - "{design: dlqr, Q: [50, 2300, 0, 0, 0, 0, 0, 0], R: [50]}"
          - "{design: dlqr, Q: [200, 2300, 0, 0, 0, 0, 0, 0], R: [50]}"
      # measurement noise per state (nominal [0.0002, 0.0005, 0.01, 0.03])
      - {key: sensing.noise_std, values: ["[0, 0, 0, 0]", "[0.0006, 0.0015, 0.03, 0.09]"]}
  # the delay margin: the largest scale of τsc's bound (23 ms at scale 1) each seed
  # survives for 10 s, the predictor redesigned for each scale
  margin: {key: delay_scale, lo: 1, hi: 16, tolerance: 0.25, duration_s: 10, at_sweep_points: true}
