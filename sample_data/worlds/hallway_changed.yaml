# The "new hallway" of the textured-grid paper (months later): the hallway with moved furniture,
# changed posters, a different global lighting (gain and offset) and a bright window region.
# Units: metres, degrees, colors 0..255. Floor (grey-green) and walls (cream) differ in hue.
name: hallway_changed
materials:
  wall:       {texture: solid, color: [218, 210, 190]}
  inner_wall: {texture: solid, color: [200, 196, 182]}
  floor:      {texture: checker, color: [92, 124, 104], color2: [104, 136, 116], scale: 0.3, reflectance: 0.5}
  ceiling:    {texture: checker, color: [238, 238, 234], color2: [220, 220, 216], scale: 0.6}
  door:       {texture: stripes, color: [128, 86, 50], color2: [116, 76, 44], scale: 0.06, angle: 90}
  glass:      {texture: solid, color: [190, 215, 225], transparent: true, no_return: true}
  # the classroom's glass doors: cameras see through, the scanner got nothing through or behind them
  glass_door: {texture: solid, color: [190, 215, 225], transparent: true, no_return: true, stops_laser: true}
  bright_window: {texture: solid, color: [245, 245, 235], emission: 1.5, no_return: true}
  bench:      {texture: stripes, color: [90, 60, 40], color2: [70, 45, 30], scale: 0.08, angle: 90}
  bin:        {texture: solid, color: [40, 90, 160]}
  table_top:  {texture: solid, color: [242, 242, 240]}
  table_under: {texture: solid, color: [22, 22, 24], reflectance: 0.1}
  metal:      {texture: solid, color: [95, 97, 100]}
  board:      {texture: noise, color: [30, 70, 40], color2: [50, 95, 60], scale: 0.2, seed: 5}
  poster_sun: {texture: image, image: textures/poster_a.png, size: [0.6, 0.9]}
  poster_bars: {texture: image, image: textures/poster_b.png, size: [0.7, 1.0]}
  poster_grad: {texture: gradient, color: [230, 90, 60], color2: [250, 220, 120], scale: 1.0}
  poster_chk: {texture: checker, color: [30, 30, 120], color2: [235, 235, 235], scale: 0.12}
floor: floor
ceiling: ceiling
walls:
  # outer walls
  - from: [0, 0]
    to: [17.5, 0]
    height: 3.0
    material: wall
    openings:
      - {offset: 3.5, width: 1.8, bottom: 1.0, top: 2.4, panel: glass}
      - {offset: 8.0, width: 1.8, bottom: 1.0, top: 2.4, panel: bright_window}
      - {offset: 12.5, width: 1.8, bottom: 1.0, top: 2.4, panel: glass}
  - from: [17.5, 0]
    to: [17.5, 22.5]
    height: 3.0
    material: wall
    openings:
      - {offset: 3.5, width: 0.9, top: 2.1, panel: door}
      - {offset: 7.5, width: 0.9, top: 2.1, panel: door}
      - {offset: 11.5, width: 0.9, top: 2.1, panel: door}
      - {offset: 15.5, width: 0.9, top: 2.1, panel: door}
      - {offset: 19.5, width: 0.9, top: 2.1, panel: door}
  - from: [17.5, 22.5]
    to: [0, 22.5]
    height: 3.0
    material: wall
    openings:
      - {offset: 4.0, width: 0.9, top: 2.1, panel: door}
      - {offset: 12.0, width: 0.9, top: 2.1, panel: door}
  - from: [0, 22.5]
    to: [0, 0]
    height: 3.0
    material: wall
    openings:
      - {offset: 5.0, width: 0.9, top: 2.1, panel: door}
      - {offset: 10.0, width: 0.9, top: 2.1, panel: door}
      - {offset: 15.0, width: 0.9, top: 2.1, panel: door}
  # the central classroom, with two glass doors on its west side
  - {from: [2.8, 2.8], to: [14.7, 2.8], height: 3.0, material: inner_wall}
  - {from: [14.7, 2.8], to: [14.7, 19.7], height: 3.0, material: inner_wall}
  - {from: [14.7, 19.7], to: [2.8, 19.7], height: 3.0, material: inner_wall}
  - from: [2.8, 19.7]
    to: [2.8, 2.8]
    height: 3.0
    material: inner_wall
    openings:
      - {offset: 4.5, width: 1.6, top: 2.2, panel: glass_door}
      - {offset: 11.0, width: 1.6, top: 2.2, panel: glass_door}
furniture:
  - {type: box, center: [17.1, 5.5], size: [0.4, 1.6, 0.45], material: bench}
  - {type: box, center: [3.2, 22.1], size: [0.35, 0.35, 0.7], material: bin}
  - {type: box, center: [0.3, 18.0], size: [0.35, 0.35, 0.7], material: bin}
  # classroom furniture, seen only through the glass doors
  - {type: table, center: [6.0, 8.0], size: [1.6, 0.8, 0.75], material: metal, top: table_top, underside: table_under}
  - {type: table, center: [7.0, 15.0], size: [1.6, 0.8, 0.75], yaw: 30, material: metal, top: table_top, underside: table_under}
  - {type: table, center: [10.0, 11.0], size: [1.6, 0.8, 0.75], yaw: 90, material: metal, top: table_top, underside: table_under}
  - {type: box, center: [14.5, 11.0], size: [0.1, 3.0, 1.2], material: board}
posters:
  - {center: [0.07, 3.0, 1.6], size: [0.7, 1.0], yaw: 0, material: poster_bars}
  - {center: [17.43, 13.5, 1.6], size: [0.8, 0.8], yaw: 180, material: poster_chk}
  - {center: [9.0, 22.43, 1.6], size: [1.0, 0.7], yaw: -90, material: poster_grad}
  - {center: [6.0, 2.73, 1.5], size: [0.6, 0.9], yaw: -90, material: poster_sun}
  - {center: [14.77, 16.0, 1.6], size: [0.6, 0.9], yaw: 0, material: poster_bars}
lighting:
  ambient: 0.45
  gain: 1.25
  offset: 0.06
  background: [160, 200, 235]
  points:
    - {position: [1.4, 1.4, 2.9], intensity: 0.35, range: 5}
    - {position: [16.1, 1.4, 2.9], intensity: 0.35, range: 5}
    - {position: [16.1, 21.1, 2.9], intensity: 0.35, range: 5}
    - {position: [1.4, 21.1, 2.9], intensity: 0.35, range: 5}
    - {position: [8.75, 11.25, 2.9], intensity: 0.4, range: 6}
scanner:
  height: 1.5
  stations:
    - {position: [1.4, 1.4], yaw: 45}
    - {position: [8.75, 1.4]}
    - {position: [16.1, 1.4], yaw: 135}
    - {position: [16.1, 7.5], yaw: 90}
    - {position: [16.1, 15.0], yaw: 90}
    - {position: [16.1, 21.1], yaw: -135}
    - {position: [8.75, 21.1], yaw: 180}
    - {position: [1.4, 21.1], yaw: -45}
    - {position: [1.4, 15.0], yaw: -90}
    - {position: [1.4, 7.5], yaw: -90}
robot:
  waypoints:
    - [1.4, 1.4]
    - [16.1, 1.4]
    - [16.1, 21.1]
    - [1.4, 21.1]
