frame: world
scans:
  - id: scan_00
    file: scan_00.ply
    pose: {translation: [0, 0, 1.5], rotation: [1, 0, 0, 0]}
  - id: scan_01
    file: scan_00.ply
    pose: {translation: [1, 0, 1.5], rotation: [0.7071068, 0, 0, 0.7071068]}
