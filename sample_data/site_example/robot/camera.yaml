# texgrid camera: pinhole, optical frame x right, y down, z forward; mounting relative to the robot base
width: 320
height: 240
hfov_deg: 48
height_m: 0.19
pitch_deg: 0
x_m: 0
y_m: 0
