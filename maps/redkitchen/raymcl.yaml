# raymcl localizer config for the redkitchen recording (Microsoft 7-Scenes, a hand-held Kinect
# v1; the frames are in ../shared/data/redkitchen, not in this repository). It is the default
# configuration (see maps/office/raymcl.yaml for every key and its default) with the depth
# camera of 7-Scenes: fx = fy = 585, cx = 320, cy = 240 at 640 x 480.
#
# There is no map file here: the map is fused from the recording itself by `make redkitchen`
# (scripts/redkitchen.sh; README "Getting a map"), which passes it with --map:
#   build/bin/raymcl-map fuse --frames ../shared/data/redkitchen --intrinsics 640,480,585,585,320,240 \
#     --last 149 --gravity ../shared/data/redkitchen/gravity-direction.txt --out build/redkitchen/map.ply
#   build/bin/raymcl-replay --config maps/redkitchen/raymcl.yaml --map build/redkitchen/map.ply ...
camera:
  intrinsics: [640, 480, 585.0, 585.0, 320.0, 240.0]  # W, H, fx, fy, cx, cy (7-Scenes depth camera)
