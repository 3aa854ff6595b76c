# Two real laser scans of one room from two stations (PointCloudLibrary/data tutorials, BSD-3;
# xyz only, no color). room_scan1 defines the frame; room_scan2 starts from the initial guess of
# PCL's NDT tutorial (translation 1.79387, 0.720047, 0; yaw 0.6931 rad), which `texgrid register` refines.
frame: world
scans:
  - id: room_scan1
    file: room_scan1.pcd
    pose: {translation: [0, 0, 0], rotation: [1, 0, 0, 0]}
  - id: room_scan2
    file: room_scan2.pcd
    pose: {translation: [1.79387, 0.720047, 0], rotation: [0.94055, 0, 0, 0.33965]}
