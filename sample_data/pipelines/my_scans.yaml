# Pointing texgrid at your own data: a folder of colored scans (PLY, PCD, XYZ, PTS) with a rough
# scans.yaml (initial poses within ~0.5 m and ~10 deg), and optionally a robot log for localization.
#
#   my_site/
#     scans.yaml           # design.md schema: id, file, pose {translation, rotation [qw,qx,qy,qz]}
#     scans/scan_00.ply ...
#     robot/               # optional: log.clf, camera.yaml, images.csv, images/
#
# `texgrid run my_site/pipeline.yaml -o work/my_site` with this file copied to my_site/pipeline.yaml.
name: my_site
inputs:
  scans: scans.yaml
  robot: robot            # leave out when there is no robot log
register:
  method: gicp            # gicp | ndt | icp; `register: false` keeps the poses as they are
build:
  backends: [openvdb]
  resolution: 0.05
  max_range: 30
floor:
  args: [--z-min, "0.05", --z-max, "0.5"]
mesh:
  styles: [blocks, smooth]
  format: glb
localize:
  - {sensor: laser, particles: 200}
eval: true
