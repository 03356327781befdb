# eq. 5.1: 1/3·sin(2πX/5) + 2/3·cos(2πX/12), scaled to `amplitude`; X advances x_step a step,
# so the mixture repeats every 60 / x_step = 240 steps and its fast part every 20.
name: mixture
shape: mixture
servos: 2
amplitude: 0.4
x_step: 0.25
lag: 6
train_periods: 3
