# raymcl localizer config for the bundled office floor (40 x 30 m). Every key is optional; the
# value shown is the default unless marked "map-specific". Paths are relative to this file.
# Flags (--map, --particles, --init-pose, ...) override what is here.
map:
  file: office.ply        # map-specific: mesh of the building (PLY, OBJ, STL, Collada, glTF)
  scale: 1.0              # multiply coordinates (0.0254 for inches)
  up_axis: z              # the file's up axis (x, y or z); rotated onto +Z
camera:
  intrinsics: [640, 480, 525.0, 525.0, 319.5, 239.5]  # W, H, fx, fy, cx, cy (Kinect-class)
  T_body_cam:             # camera optical frame in the body frame (SPEC §1)
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [-90.0, 0.0, -90.0]   # optical Z along body +X (the default)
likelihood:               # SPEC §2
  width: 20               # W of the likelihood image
  height: 15              # H
  window: 5               # odd median window (full-resolution pixels) per decimated pixel
  sigma2: 0.01            # inverse-depth variance (1/m)^2; seed 0.1 (see README "Tuning")
  beta: 0.2               # weight of the normal vs the uniform floor; seed 0.01
  d_min: 0.5              # nearest valid depth (m)
  d_max: 8.0              # farthest valid depth (m); a simulated miss reads 1/d_max
  tempering: 1.0          # exponent on the per-particle log-likelihood
filter:                   # SPEC §3
  particles: 1000         # after a pose initialisation
  global_particles: 20000 # after a global initialisation
  seed: 1
  adaptive: true          # KLD-adaptive particle count
  resample_ess_ratio: 0.5 # resample when ESS < ratio * N
  recovery: true          # augmented-MCL injection
  alpha_slow: 0.001
  alpha_fast: 0.1
  max_injection_fraction: 0.25
  tracking_sigma_xy: 0.5  # position sigma (m) below which one cluster is TRACKING
  tracking_cluster_mass: 0.8
  lost_sigma_xy: 3.0      # position sigma (m) above which the status is LOST
global_search:            # first frame after a global init: annealed search (README "Tuning")
  rounds: 6               # annealing rounds, each one more weighing of the global cloud (0: off)
  ess_fraction: 0.1       # ESS share each round keeps (sets its likelihood power step)
  sigma_xy: 0.3           # first-round jitter (m), shrinking by `shrink` each round
  sigma_z: 0.05           # m
  sigma_yaw: 0.15         # rad
  sigma_tilt: 0.02        # rad, roll and pitch
  shrink: 0.6
kld:                      # Fox 2003
  epsilon: 0.05
  z_quantile: 2.33
  bin_xyz: 0.25           # m
  bin_yaw_deg: 10.0
  n_min: 100
  n_max: 10000
motion:                   # alpha-model (Probabilistic Robotics), per VO step
  alpha_trans_from_trans: 0.05
  alpha_trans_from_rot: 0.02
  alpha_rot_from_rot: 0.05
  alpha_rot_from_trans: 0.02
  floor_trans: 0.005      # m
  floor_rot: 0.002        # rad
  constant_velocity_inflation: 3.0
  max_speed: 3.0          # m/s; faster VO deltas are rejected
  max_turn_rate: 3.0      # rad/s
  velocity_decay: 1.0
free_space:
  cell_size: 0.25
  min_height: 1.0
  max_height: 1.8
  wall_margin: 0.3
init:
  mode: none              # none (wait for RAYMCL_INIT), pose, or global
  # pose: [x, y, z, qw, qx, qy, qz]   # camera optical frame in the map
  sigma: [0.3, 0.3, 0.05, 2.0, 2.0, 5.0]   # m, m, m, deg, deg, deg
  height: [1.0, 1.8]      # camera height above the floor for global init (m)
lcm:
  url: ""                 # "" = LCM's default (udpm, ttl=0: stays on this host)
  out_url: ""             # "" = same as url
  particles_rate_hz: 2.0
  particles_max: 2000
  status_rate_hz: 1.0
  odometry_wait_s: 0.05   # how long a frame waits for its VO before constant velocity
