# raymcl localizer config for the bundled furnished room (6 x 5 m). Every key is optional; the
# value shown is the default unless marked "map-specific". Paths are relative to this file.
# Flags (--map, --particles, --init-pose, ...) override what is here.
map:
  file: room.ply          # map-specific: mesh of the building (PLY, OBJ, STL, Collada, glTF)
  scale: 1.0              # multiply coordinates (0.0254 for inches)
  up_axis: z              # the file's up axis (x, y or z); rotated onto +Z
camera:
  intrinsics: [640, 480, 525.0, 525.0, 319.5, 239.5]  # W, H, fx, fy, cx, cy (Kinect-class)
  T_body_cam:             # camera optical frame in the body frame (docs/frames.md)
    xyz: [0.0, 0.0, 0.0]
    rpy_deg: [-90.0, 0.0, -90.0]   # optical Z along body +X (the default)
likelihood:               # docs/measurement_model.md
  width: 20               # W of the likelihood image
  height: 15              # H
  window: 5               # odd median window (full-resolution pixels) per decimated pixel
  sigma2: 0.01            # inverse-depth variance (1/m)^2 (see README "Tuning")
  beta: 0.2               # weight of the normal vs the uniform floor
  d_min: 0.5              # nearest valid depth (m)
  d_max: 8.0              # farthest valid depth (m); a simulated miss reads 1/d_max
  tempering: 1.0          # exponent on the per-particle log-likelihood
filter:                   # docs/filter.md
  particles: 1000         # after a pose initialisation
  global_particles: 5000  # most particles of a global cloud (initialisation, relocalization)...
  global_particles_per_m2: 20.0  # ... which has this many per m^2 of free space...
  global_particles_min: 5000     # ... and at least this many
  seed: 1
  adaptive: true          # KLD-adaptive particle count
  resample_ess_ratio: 0.5 # resample when ESS < ratio * N
  recovery: true          # kidnap detection and relocalization (docs/filter.md section 7)
  particle_packets: off   # packets across particles: off, on, auto (docs/ray_casting.md 3)
recovery:                 # the monitor: when the fit of the best particle collapses...
  fast_time_s: 0.3        # time constant of its short-term average (s)
  slow_time_s: 10.0       # time constant of its long-term average (s)
  drop_ratio: 0.75        # suspect when short-term < drop_ratio * long-term ...
  collapse_s: 1.0         # ... having fallen by that ratio within this long (s; slower is the map's holes) ...
  jump_ratio: 0.8         # ... or since one frame's fit fell below this times the short-term fit ...
  dead_reckoning_s: 0.5   # ... (at any pace after this long without odometry: the estimate may drift) ...
  min_fit: 0.35           # ... or short-term < min_fit ...
  fit_sigma2: 0.01        # the fit's own sigma2 (1/m)^2: the thresholds hold for any likelihood.sigma2
  hold_s: 0.3             # ... for this long (s)
  min_valid_pixels: 20    # frames with fewer scored pixels are not judged
  off_floor: true         # judge the fit without the pixels on the frame's floor (it fits anywhere)
  switch_log_ratio: 20.0  # a searched candidate replaces the cloud after gaining this many nats (x tempering)
  min_lead_s: 1.0         # ... while leading for this long (s)
  max_search_s: 3.0       # a candidate that has not won by then is dropped (s)
  cooldown_s: 0.3         # pause before the next search (s)
  confirm_distance_m: 0.5 # a candidate this close to the cloud's estimate ...
  confirm_heading_deg: 20.0 # ... and this near its heading confirms it
  verify_searches: 2      # after a global init or a switch, up to this many searches check it
  verify_delay_s: 0.5     # ... the first this long after (s)
status:                   # docs/filter.md section 8
  tracking_sigma_xy: 0.5  # position sigma (m) below which one cluster is TRACKING
  tracking_cluster_mass: 0.8
  lost_sigma_xy: 3.0      # position sigma (m) above which the status is LOST
  lost_fit: 0.15          # short-term fit below which the status is LOST
global_search:            # first frame of a global cloud: annealed search (README "Tuning")
  rounds: 6               # annealing rounds, each one more weighing of the global cloud (0: off)
  ess_fraction: 0.1       # ESS share each round keeps (sets its likelihood power step)
  sigma_xy: 0.3           # first-round jitter (m), shrinking by `shrink` each round
  sigma_z: 0.05           # m
  sigma_yaw: 0.15         # rad
  sigma_tilt: 0.02        # rad, roll and pitch
  shrink: 0.6
  floor_share: 0.75       # where the frame shows the floor, this share of global samples takes
  floor_height_sigma: 0.05  # ... the camera height from it (sigma m) ...
  floor_tilt_sigma_deg: 1.0 # ... and its tilt (sigma deg)
kld:                      # Fox 2003
  epsilon: 0.05
  z_quantile: 2.33
  bin_xyz: 0.25           # m
  bin_yaw_deg: 10.0
  n_min: 100
  n_max: 10000
motion:                   # docs/filter.md eq. 3.1: noise per metre, per radian and per second
  trans_per_metre: 0.03   # sigma (m) a position accumulates over 1 m travelled
  trans_per_radian: 0.01  # sigma (m) over 1 rad turned
  rot_per_radian: 0.03    # sigma (rad) over 1 rad turned
  rot_per_metre: 0.01     # sigma (rad) over 1 m travelled
  trans_per_second: 0.01  # sigma (m) of the random walk over 1 s
  rot_per_second: 0.005   # sigma (rad) of the random walk over 1 s
  accel_trans: 0.2        # without odometry, up to odometry_memory after the last VO delta: sigma
                          # of the velocity change over 1 s ((m/s)/sqrt(s)), the VO's velocity kept
  accel_rot: 0.5          # ... of the turn rate ((rad/s)/sqrt(s))
  accel_trans_no_odometry: 1.0  # from 2 x odometry_memory without VO on (or with none ever): the
                          # camera's own accelerations, which the frames must follow
  accel_rot_no_odometry: 2.0  # ... of the turn rate
  odometry_memory: 2.0    # s the VO's last velocity is trusted; the sigmas then grow linearly over
                          # as long again (docs/filter.md eq. 3.3)
  no_odometry_inflation: 2.0  # pose noise multiplier without odometry
  initial_speed_sigma: 0.5  # sigma (m/s) of a new particle's unknown velocity
  initial_turn_sigma: 0.5   # sigma (rad/s) of its unknown turn rate
  max_speed: 3.0          # m/s; faster odometry deltas are rejected
  max_turn_rate: 3.0      # rad/s
  use_message_covariance: true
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
  odometry_absent_s: 1.0  # no VO for this long: VO is absent, frames go at once (the next VO ends it)
  queue_capacity: 30      # daemon: LCM's receive queue per channel (messages not yet handled)
budget:                   # daemon: the particle ceiling, so that a step fits the frame period
  enabled: true
  margin: 0.7             # share of the frame period a filter step may take
  window: 16              # recent steps whose median cost per particle is used
  rise: 0.25              # share of the way to a higher ceiling taken per step
  probe_particles: 0      # >0 (e.g. 32): weigh that many of a new cloud first and cut its first
                          # step to fit the period (on time, but from fewer particles); 0: no probe
  assumed_rate_hz: 30.0   # ... at this frame rate until the input's period is measured
