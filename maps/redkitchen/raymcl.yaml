# raymcl localizer config for the redkitchen recording (Microsoft 7-Scenes, a hand-held Kinect
# v1; the frames are in ../shared/data/redkitchen, not in this repository): the default
# configuration (see maps/office/raymcl.yaml for every key and its default) with the depth
# camera of 7-Scenes, fx = fy = 585, cx = 320, cy = 240 at 640 x 480, and the likelihood
# calibrated for REAL depth against a FUSED map (README "Tuning"): real Kinect errors and map
# errors are correlated across neighbouring pixels, so the 300 pixels of a frame carry far less
# than 300 independent pieces of evidence. The defaults (sigma2 0.01, tempering 1) are calibrated
# on simulated, independent pixel noise; with them the posterior on real data is overconfident
# (under 5 % of estimates within their 3-sigma ellipse). These two values are a property of the
# sensor and of fused maps, not of this kitchen: use them for any real camera in a scanned map.
# The relocalizer's switch threshold scales with the tempering (recovery.switch_log_ratio is in
# untempered nats), so kidnap recovery needs no other change.
#
# There is no map file here: the map is fused from the recording itself by `make redkitchen`
# (scripts/redkitchen.sh; README "Getting a map"), which passes it with --map:
#   build/bin/raymcl-map fuse --frames ../shared/data/redkitchen --intrinsics 640,480,585,585,320,240 \
#     --last 149 --gravity ../shared/data/redkitchen/gravity-direction.txt --out build/redkitchen/map.ply
#   build/bin/raymcl-replay --config maps/redkitchen/raymcl.yaml --map build/redkitchen/map.ply ...
camera:
  intrinsics: [640, 480, 585.0, 585.0, 320.0, 240.0]  # W, H, fx, fy, cx, cy (7-Scenes depth camera)
likelihood:
  sigma2: 0.003      # inverse-depth variance (1/m)^2: a fused map is sharp where it has data
  tempering: 0.1     # each frame counts as ~1/10 of its pixels' product (correlated errors)
