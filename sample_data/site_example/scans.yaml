# Three colored scans of a corridor: scan_00 at its surveyed pose (it defines the map frame, the frame
# of robot/groundtruth.tum), the others as a surveyor would jot them down (within ~0.3 m and ~5 deg);
# `texgrid register` refines them. Made by `texgrid simulate hallway.yaml --seed 7`, thinned
# to 4 cm with `texgrid convert --voxel 0.04`.
frame: world
scans:
  - id: scan_00
    file: scans/scan_00.ply
    pose: {translation: [1.40, 1.40, 1.50], rotation: [0.92388, 0, 0, 0.38268]}
  - id: scan_01
    file: scans/scan_01.ply
    pose: {translation: [8.71, 1.56, 1.54], rotation: [0.9999, -0.0070, -0.0078, 0.0011]}
  - id: scan_02
    file: scans/scan_02.ply
    pose: {translation: [16.38, 1.53, 1.46], rotation: [0.3666, -0.0014, -0.0074, 0.9304]}
