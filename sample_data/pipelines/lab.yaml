# The lab of the textured-grid paper, simulated: an open room ~12 x 15 x 2.5 m with furniture.
# `texgrid run sample_data/pipelines/lab.yaml -o work/lab`
name: lab
simulate:
  world: ../worlds/lab.yaml   # paths are relative to this file
  preset: small               # small: seconds; full: paper scale
  seed: 1
register:
  method: gicp
build:
  backends: [openvdb, octomap]
  resolution: 0.05
floor: {}
mesh:
  styles: [blocks, smooth]
  format: glb
localize:
  - {sensor: laser, particles: 100, seed: 1}
  - {sensor: camera, particles: 100, seed: 1}
  - {sensor: floorline, particles: 100, seed: 1}
eval: true
# The seed paper's Fig. 3: camera (and floorline) against laser, every seed against every seed.
# The paper ran six seeds; three keep the demo short.
sweep:
  sensors: [camera, floorline]
  reference: laser
  particles: [12, 25, 50, 100]
  seeds: 3
