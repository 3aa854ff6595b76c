# Real data nobody here made: two laser scans of one room from two stations (PCL's tutorial data,
# sample_data/real/, BSD-3), registered from a rough guess, then a 10 cm grid, floor map and mesh.
# The scans have no color and there is no robot log, so there is no localization.
#   texgrid run sample_data/pipelines/room.yaml -o work/room
name: room
inputs:
  scans: ../real/room_scans.yaml
register:
  method: gicp
  voxel: 0.1   # ~112k points per scan over 30 m: levels 0.8, 0.2, 0.1 m
build:
  backends: [openvdb]
  resolution: 0.1
floor: {}
mesh:
  styles: [blocks]
  format: glb
eval: false
