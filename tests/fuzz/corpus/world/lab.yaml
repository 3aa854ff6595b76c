# The "lab" of the textured-grid paper: an open room of about 12 x 15 x 2.5 m with furniture.
# Units: metres, degrees, colors 0..255. Floor and walls differ in hue (blue-grey carpet, warm
# beige walls) so that a floor-boundary localizer can find the floor line.
name: lab
materials:
  wall:        {texture: solid, color: [212, 200, 178], reflectance: 0.8}
  partition:   {texture: stripes, color: [200, 188, 165], color2: [185, 172, 150], scale: 0.6, angle: 0}
  floor:       {texture: noise, color: [62, 84, 118], color2: [88, 110, 142], scale: 0.35, seed: 3, reflectance: 0.5}
  ceiling:     {texture: checker, color: [236, 236, 232], color2: [214, 214, 210], scale: 0.6}
  door:        {texture: stripes, color: [122, 80, 48], color2: [108, 70, 40], scale: 0.05, angle: 90}
  glass:       {texture: solid, color: [190, 215, 225], transparent: true, no_return: true}
  table_top:   {texture: solid, color: [242, 242, 240]}
  table_under: {texture: solid, color: [22, 22, 24], reflectance: 0.1}
  metal:       {texture: solid, color: [95, 97, 100]}
  box_red:     {texture: checker, color: [186, 58, 46], color2: [140, 38, 30], scale: 0.2}
  box_green:   {texture: noise, color: [50, 120, 60], color2: [110, 170, 90], scale: 0.15, seed: 11}
  cabinet:     {texture: gradient, color: [70, 70, 80], color2: [150, 150, 165], scale: 1.2}
  wood:        {texture: solid, color: [112, 76, 46]}
  books:       {texture: stripes, color: [150, 42, 40], color2: [38, 62, 140], scale: 0.045, angle: 0, reflectance: 0.3}
  absorbent:   {texture: solid, color: [30, 30, 34], no_return: true}
  poster_sun:  {texture: image, image: textures/poster_a.png, size: [0.6, 0.9]}
  poster_bars: {texture: image, image: textures/poster_b.png, size: [0.7, 1.0]}
  poster_grad: {texture: gradient, color: [235, 205, 60], color2: [60, 120, 205], scale: 1.0}
  poster_chk:  {texture: checker, color: [20, 20, 20], color2: [240, 240, 240], scale: 0.1}
floor: floor
ceiling: ceiling
walls:
  - from: [0, 0]
    to: [12, 0]
    height: 2.5
    material: wall
    openings:
      - {offset: 2.0, width: 1.5, bottom: 0.9, top: 2.0, panel: glass}
      - {offset: 7.5, width: 1.5, bottom: 0.9, top: 2.0, panel: glass}
  - from: [12, 0]
    to: [12, 15]
    height: 2.5
    material: wall
    openings:
      - {offset: 5.5, width: 1.0, bottom: 0.0, top: 2.1, panel: door}
  - {from: [12, 15], to: [0, 15], height: 2.5, material: wall}
  - from: [0, 15]
    to: [0, 0]
    height: 2.5
    material: wall
    openings:
      - {offset: 11.0, width: 0.9, bottom: 0.0, top: 2.1, panel: door}
  - {from: [4, 9], to: [8, 9], height: 2.0, thickness: 0.1, material: partition}
furniture:
  - {type: table, center: [3.0, 4.0], size: [1.6, 0.8, 0.75], material: metal, top: table_top, underside: table_under}
  - {type: table, center: [3.2, 11.0], size: [1.6, 0.8, 0.75], yaw: 90, material: metal, top: table_top, underside: table_under}
  - {type: table, center: [7.5, 5.5], size: [1.2, 1.2, 0.72], yaw: 20, material: metal, top: table_top, underside: table_under}
  - {type: box, center: [9.5, 3.2], size: [0.6, 0.6, 0.8], material: box_red}
  - {type: box, center: [9.6, 12.6], size: [1.0, 0.5, 1.2], yaw: 30, material: box_green}
  - {type: box, center: [11.55, 9.0], size: [0.6, 1.2, 1.9], material: cabinet}
  - {type: box, center: [6.0, 9.45], size: [0.8, 0.6, 0.5], material: absorbent}
  - {type: bookcase, center: [0.3, 7.5], size: [1.8, 0.4, 2.0], yaw: 90, material: wood, front: books}
  - {type: bookcase, center: [8.0, 14.7], size: [2.0, 0.4, 1.8], material: wood, front: books}
posters:
  - {center: [11.93, 3.5, 1.5], size: [0.6, 0.9], yaw: 180, material: poster_sun}
  - {center: [5.0, 0.07, 1.5], size: [0.7, 1.0], yaw: 90, material: poster_bars}
  - {center: [6.0, 8.94, 1.4], size: [1.0, 0.7], yaw: -90, material: poster_grad}
  - {center: [0.07, 12.5, 1.4], size: [0.8, 0.8], yaw: 0, material: poster_chk}
lighting:
  ambient: 0.55
  gain: 1.0
  offset: 0.0
  background: [150, 190, 230]
  points:
    - {position: [3, 4, 2.4], intensity: 0.35, range: 5}
    - {position: [9, 4, 2.4], intensity: 0.35, range: 5}
    - {position: [3, 11, 2.4], intensity: 0.35, range: 5}
    - {position: [9, 11, 2.4], intensity: 0.35, range: 5}
scanner:
  height: 1.5
  stations:
    - {position: [1.5, 1.5]}
    - {position: [6.0, 2.5], yaw: 30}
    - {position: [10.5, 1.5], yaw: 90}
    - {position: [5.5, 7.0]}
    - {position: [10.0, 7.5], yaw: 180}
    - {position: [1.8, 8.5], yaw: -45}
    - {position: [6.0, 12.0]}
    - {position: [2.0, 13.5], yaw: 60}
    - {position: [10.5, 13.8], yaw: 200}
robot:
  waypoints:
    - [1.5, 1.5]
    - [10.5, 1.5]
    - [10.8, 6.5]
    - [10.6, 11.0]
    - [6.0, 10.6]
    - [6.0, 13.3]
    - [1.5, 13.3]
    - [1.5, 6.0]
