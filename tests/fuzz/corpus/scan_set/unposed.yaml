frame: world
scans:
  - id: scan_00
    file: scan_00.ply
    pose: {translation: [0, 0, 1.5], rotation: [1, 0, 0, 0]}
  - id: scan_01
    file: scan_00.ply
registration:
  method: gicp
  scans:
    - {id: scan_00, fitness: 1, rmse_m: 0, iterations: 0, converged: true}
  pairs: []
  candidate_pairs:
    - {source: scan_01, target: scan_00, matches: 12, inliers: 3, fitness: 0, overlap: 0, kept: false, why: "no estimate"}
    - {source: scan_02, target: scan_00, matches: 0, inliers: 0, fitness: 0, overlap: 0, kept: false}
  left_out: ["scan_02: matches no other scan reliably"]
