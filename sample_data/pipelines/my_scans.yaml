# Pointing texgrid at your own data: a folder of colored scans (PLY, PCD, XYZ, PTS) with a rough
# scans.yaml (initial poses within ~0.5 m and ~10 deg), and optionally a robot log for localization.
#
#   my_site/
#     scans.yaml           # design.md schema: id, file, pose {translation, rotation [qw,qx,qy,qz]}
#     scans/scan_00.ply ...
#     robot/               # optional: log.clf, camera.yaml, images.csv, images/
#
# This file runs as it is on the example site shipped in sample_data/site_example/:
#   texgrid run sample_data/pipelines/my_scans.yaml -o work/my_site
# For your data, copy it beside your scans.yaml and change the paths below.
name: my_site
inputs:
  scans: ../site_example/scans.yaml   # relative to this file
  robot: ../site_example/robot        # a robot log folder (leave out when there is none)
register:
  method: gicp            # gicp | ndt | icp; `register: false` keeps the poses as they are
  level: off              # auto: rotate the map so that the floor is z = 0 (RGB-D, handheld poses)
build:
  backends: [openvdb]
  resolution: 0.05
  max_range: 30
floor:
  z_min: 0.05            # the obstacle band above the floor [m] (texgrid floor --z-min, --z-max)
  z_max: 0.5
mesh:
  styles: [blocks, smooth]
  format: glb
localize:                             # needs a robot log
  - {sensor: laser, particles: 200}
eval: true
