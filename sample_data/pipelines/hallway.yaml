# The hallway of the textured-grid paper, simulated: a loop corridor ~17.5 x 22.5 x 3 m with large
# uniform walls, glass doors onto an unmapped room and repeated doorways. Includes the kidnapped-robot
# run (global localization with 1,000 particles).
name: hallway
simulate:
  world: ../worlds/hallway.yaml
  preset: demo      # every station and the whole loop; small: 3 stations, 12 frames
  seed: 2
register:
  method: gicp
  voxel: 0.1   # coarse levels 0.8, 0.2, 0.1 m: enough for a 5 cm grid, half the CPU
build:
  backends: [openvdb]
  resolution: 0.05
floor: {}
mesh:
  styles: [blocks]
  format: glb
localize:
  - {sensor: laser, particles: 100, seed: 1}
  - {sensor: camera, particles: 100, seed: 1}
  - {sensor: laser, particles: 1000, global: true, seed: 1, name: laser-global}
eval: true
