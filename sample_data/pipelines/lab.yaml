# The lab of the textured-grid paper, simulated: an open room ~12 x 15 x 2.5 m with furniture.
# `texgrid run sample_data/pipelines/lab.yaml -o work/lab`
name: lab
simulate:
  world: ../worlds/lab.yaml   # paths are relative to this file
  preset: demo                # demo: all 9 stations, the whole loop (89 updates); small: 3 stations, 12 frames
  seed: 1
register:
  method: gicp
  # 0.1 m finest level (0.8, 0.2, 0.1): half the CPU of the 5 cm default on these 2.85M points and
  # as close to the true poses (docs/experiments.md, "The first run")
  voxel: 0.1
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
# The paper ran six seeds; two (4 run pairs per count) keep the whole loop's sweep to about a minute.
sweep:
  sensors: [camera, floorline]
  reference: laser
  particles: [12, 25, 50, 100]
  seeds: 2
