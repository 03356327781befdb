# The anticlockwise-turn training set of §5.3: a constant pulse on servo 1, out-of-phase
# waves on servos 2 and 3.
name: turn
shape: sine
servos: 3
amplitude: 0.4
period: 24
lag: 6
pulse_servos: [0]
pulse_level: 0.3
train_periods: 10
