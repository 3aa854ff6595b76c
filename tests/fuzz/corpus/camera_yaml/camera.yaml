width: 320
height: 240
hfov_deg: 48
height_m: 0.19
pitch_deg: 0
x_m: 0
y_m: 0
