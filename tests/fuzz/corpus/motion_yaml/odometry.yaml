model: odometry
alpha1: 0.05
alpha2: 0.02
alpha3: 0.1
alpha4: 0.01
