# A three-storey office building of 24 x 14 m: a corridor along each storey (y 6..8) with rooms
# south and north of it, and a lift shaft (x 11..13, y 8..10) through every slab. Each storey's
# rooms are divided differently, so a wall of one storey stands in the open floor of another.
# Units: metres, degrees, colors 0..255. Storeys stand on 0.2 m slabs; a wall without a height
# reaches the slab above. Poster and scanner heights are above the storey's floor.
name: building
materials:
  wall:        {texture: solid, color: [212, 200, 178], reflectance: 0.8}
  partition:   {texture: stripes, color: [200, 188, 165], color2: [185, 172, 150], scale: 0.6, angle: 0}
  shaft:       {texture: noise, color: [150, 150, 155], color2: [120, 120, 128], scale: 0.3, seed: 5}
  floor:       {texture: noise, color: [62, 84, 118], color2: [88, 110, 142], scale: 0.35, seed: 3, reflectance: 0.5}
  ceiling:     {texture: checker, color: [236, 236, 232], color2: [214, 214, 210], scale: 0.6}
  door:        {texture: stripes, color: [122, 80, 48], color2: [108, 70, 40], scale: 0.05, angle: 90}
  lift_door:   {texture: solid, color: [160, 162, 168]}
  glass:       {texture: solid, color: [190, 215, 225], transparent: true, no_return: true}
  table_top:   {texture: solid, color: [242, 242, 240]}
  table_under: {texture: solid, color: [22, 22, 24], reflectance: 0.1}
  metal:       {texture: solid, color: [95, 97, 100]}
  box_red:     {texture: checker, color: [186, 58, 46], color2: [140, 38, 30], scale: 0.2}
  box_green:   {texture: noise, color: [50, 120, 60], color2: [110, 170, 90], scale: 0.15, seed: 11}
  cabinet:     {texture: gradient, color: [70, 70, 80], color2: [150, 150, 165], scale: 1.2}
  wood:        {texture: solid, color: [112, 76, 46]}
  books:       {texture: stripes, color: [150, 42, 40], color2: [38, 62, 140], scale: 0.045, angle: 0, reflectance: 0.3}
  poster_sun:  {texture: image, image: textures/poster_a.png, size: [0.6, 0.9]}
  poster_bars: {texture: image, image: textures/poster_b.png, size: [0.7, 1.0]}
floor: floor
ceiling: ceiling
slab_thickness: 0.2
# The outer walls and the lift shaft, the same on every storey (YAML anchors, repeated below).
outline:
  - &south
    from: [0, 0]
    to: [24, 0]
    material: wall
    openings:
      - {offset: 2.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
      - {offset: 10.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
      - {offset: 18.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
  - &east
    from: [24, 0]
    to: [24, 14]
    material: wall
    openings:
      - {offset: 3.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
      - {offset: 10.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
  - &north
    from: [24, 14]
    to: [0, 14]
    material: wall
    openings:
      - {offset: 3.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
      - {offset: 15.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
  - &west
    from: [0, 14]
    to: [0, 0]
    material: wall
    openings:
      - {offset: 4.0, width: 1.2, bottom: 0.9, top: 2.1, panel: glass}
  - &shaft_west {from: [11, 8], to: [11, 10], material: shaft}
  - &shaft_east {from: [13, 8], to: [13, 10], material: shaft}
  - &shaft_north {from: [11, 10], to: [13, 10], material: shaft}
lighting:
  ambient: 0.55
  gain: 1.0
  offset: 0.0
  background: [150, 190, 230]
  points:
    - {position: [6, 7, 2.9], intensity: 0.35, range: 7}
    - {position: [18, 7, 2.9], intensity: 0.35, range: 7}
    - {position: [6, 7, 6.1], intensity: 0.35, range: 7}
    - {position: [18, 7, 6.1], intensity: 0.35, range: 7}
    - {position: [6, 7, 9.3], intensity: 0.35, range: 7}
    - {position: [18, 7, 9.3], intensity: 0.35, range: 7}
storeys:
  # Ground floor: three rooms south, one hall north around the lift shaft (its door open here).
  - elevation: 0.0
    height: 3.2
    walls:
      - *south
      - *east
      - *north
      - *west
      - *shaft_west
      - *shaft_east
      - *shaft_north
      - from: [0, 6]
        to: [24, 6]
        material: wall
        openings:
          - {offset: 3.5, width: 1.0}
          - {offset: 11.5, width: 1.0}
          - {offset: 19.5, width: 1.0}
      - from: [0, 8]
        to: [24, 8]
        material: wall
        openings:
          - {offset: 4.0, width: 1.0}
          - {offset: 11.5, width: 1.0}
          - {offset: 19.0, width: 1.0}
      - {from: [8, 0], to: [8, 6], material: partition}
      - {from: [16, 0], to: [16, 6], material: partition}
    furniture:
      - {type: table, center: [3.0, 2.0], size: [1.6, 0.8, 0.75], material: metal, top: table_top, underside: table_under}
      - {type: box, center: [13.5, 1.5], size: [0.6, 0.6, 0.8], material: box_red}
      - {type: bookcase, center: [23.7, 3.0], size: [1.8, 0.4, 2.0], yaw: 90, material: wood, front: books}
      - {type: box, center: [8.0, 13.3], size: [1.2, 0.6, 1.9], material: cabinet}
    posters:
      - {center: [5.0, 0.07, 1.5], size: [0.7, 1.0], yaw: 90, material: poster_bars}
    slab_holes: []
    scanner:
      height: 1.5
      stations:
        - {position: [4.0, 7.0]}
        - {position: [20.0, 7.0], yaw: 90}
        - {position: [4.0, 3.5], yaw: 30}
        - {position: [8.0, 7.0]}
        - {position: [12.0, 7.0], yaw: 45}
        - {position: [16.0, 7.0]}
        - {position: [1.5, 7.0], yaw: 180}
        - {position: [22.5, 7.0]}
        - {position: [6.0, 1.5]}
        - {position: [12.0, 3.5], yaw: 60}
        - {position: [10.0, 1.5]}
        - {position: [20.0, 3.5], yaw: 120}
        - {position: [18.0, 1.5]}
        - {position: [22.0, 5.0]}
        - {position: [3.0, 11.5]}
        - {position: [8.0, 11.0], yaw: 20}
        - {position: [12.0, 12.0]}
        - {position: [16.5, 11.0], yaw: 200}
        - {position: [21.0, 12.0]}
        - {position: [12.0, 7.5], yaw: 90}
    robot:
      waypoints: [[2.0, 7.0], [19.5, 7.0], [19.5, 11.5], [4.5, 11.5], [4.5, 7.0]]
  # First floor: two rooms south (divided at x = 12), a hall and an office north; lift door shut.
  - elevation: 3.2
    height: 3.2
    walls:
      - *south
      - *east
      - *north
      - *west
      - *shaft_west
      - *shaft_east
      - *shaft_north
      - from: [0, 6]
        to: [24, 6]
        material: wall
        openings:
          - {offset: 5.5, width: 1.0}
          - {offset: 17.5, width: 1.0}
      - from: [0, 8]
        to: [24, 8]
        material: wall
        openings:
          - {offset: 4.0, width: 1.0}
          - {offset: 11.5, width: 1.0, panel: lift_door}
          - {offset: 15.0, width: 1.0}
          - {offset: 20.0, width: 1.0, panel: door}
      - {from: [12, 0], to: [12, 6], material: partition}
      - {from: [18, 8], to: [18, 14], material: partition}
    furniture:
      - {type: table, center: [9.0, 3.0], size: [1.6, 0.8, 0.75], yaw: 90, material: metal, top: table_top, underside: table_under}
      - {type: box, center: [21.0, 1.2], size: [1.0, 0.5, 1.2], yaw: 30, material: box_green}
      - {type: bookcase, center: [9.0, 13.7], size: [2.0, 0.4, 1.8], material: wood, front: books}
    posters:
      - {center: [23.93, 5.0, 1.5], size: [0.6, 0.9], yaw: 180, material: poster_sun}
    slab_holes:
      - {min: [11.06, 8.06], max: [12.94, 9.94]}
    scanner:
      height: 1.5
      stations:
        - {position: [5.0, 7.0]}
        - {position: [19.0, 7.0], yaw: 90}
        - {position: [6.0, 3.0], yaw: 30}
        - {position: [9.0, 7.0]}
        - {position: [14.0, 7.0], yaw: 45}
        - {position: [1.5, 7.0], yaw: 180}
        - {position: [22.5, 7.0]}
        - {position: [2.0, 1.5]}
        - {position: [10.5, 1.5], yaw: 60}
        - {position: [3.0, 4.5]}
        - {position: [15.0, 3.0], yaw: 120}
        - {position: [21.0, 4.0]}
        - {position: [18.0, 1.5]}
        - {position: [3.0, 11.5]}
        - {position: [8.0, 10.5], yaw: 20}
        - {position: [15.5, 12.0]}
        - {position: [12.0, 12.5], yaw: 200}
        - {position: [21.0, 11.0]}
        - {position: [21.0, 13.0], yaw: 90}
        - {position: [17.0, 7.0]}
    robot:
      waypoints: [[2.0, 7.0], [15.5, 7.0], [15.5, 11.5], [4.5, 11.5], [4.5, 7.0]]
  # Second floor: open plan south, three rooms north (divided at x = 6 and 18); lift door shut.
  - elevation: 6.4
    height: 3.2
    walls:
      - *south
      - *east
      - *north
      - *west
      - *shaft_west
      - *shaft_east
      - *shaft_north
      - from: [0, 6]
        to: [24, 6]
        material: wall
        openings:
          - {offset: 4.0, width: 2.0}
          - {offset: 16.0, width: 2.0}
      - from: [0, 8]
        to: [24, 8]
        material: wall
        openings:
          - {offset: 2.5, width: 1.0}
          - {offset: 8.0, width: 1.0}
          - {offset: 11.5, width: 1.0, panel: lift_door}
          - {offset: 15.5, width: 1.0}
          - {offset: 20.0, width: 1.0}
      - {from: [6, 8], to: [6, 14], material: partition}
      - {from: [18, 8], to: [18, 14], material: partition}
    furniture:
      - {type: table, center: [12.0, 3.0], size: [1.2, 1.2, 0.72], yaw: 20, material: metal, top: table_top, underside: table_under}
      - {type: box, center: [4.0, 1.5], size: [0.6, 1.2, 1.9], material: cabinet}
      - {type: box, center: [20.0, 3.0], size: [0.6, 0.6, 0.8], material: box_red}
    posters:
      - {center: [0.07, 3.0, 1.4], size: [0.6, 0.9], yaw: 0, material: poster_sun}
    slab_holes:
      - {min: [11.06, 8.06], max: [12.94, 9.94]}
    scanner:
      height: 1.5
      stations:
        - {position: [6.0, 7.0]}
        - {position: [18.0, 7.0], yaw: 90}
        - {position: [12.0, 4.0], yaw: 30}
        - {position: [2.0, 7.0]}
        - {position: [10.0, 7.0], yaw: 45}
        - {position: [14.0, 7.0]}
        - {position: [22.5, 7.0]}
        - {position: [2.0, 2.0]}
        - {position: [7.0, 2.0], yaw: 60}
        - {position: [16.0, 1.5]}
        - {position: [22.0, 2.0], yaw: 120}
        - {position: [8.0, 4.5]}
        - {position: [17.0, 4.5]}
        - {position: [3.0, 11.0]}
        - {position: [8.5, 11.5], yaw: 20}
        - {position: [12.0, 12.0]}
        - {position: [16.0, 11.0], yaw: 200}
        - {position: [21.0, 11.0]}
        - {position: [21.0, 13.0], yaw: 90}
        - {position: [4.0, 4.5]}
    robot:
      waypoints: [[2.0, 7.0], [16.0, 7.0], [16.0, 11.5], [8.5, 11.5], [8.5, 7.0]]
