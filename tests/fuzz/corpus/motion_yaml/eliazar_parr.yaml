# fitted from a log
model: eliazar-parr
sigma_dd: 0.12
sigma_tt: 0.05
mu_dd: -0.01
