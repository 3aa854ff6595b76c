width: 640
height: 480
fx: 585
fy: 585
cx: 319.5
cy: 239.5
height_m: 0.19
