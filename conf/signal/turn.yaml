# The anticlockwise-turn training set of §5.3: a constant pulse on the first output, out-of-
# phase waves on the other two. (manoeuvre builds its own turn set: the pulse on the servo
# its pulse_servo names, in phase.)
name: turn
shape: sine
servos: 3
amplitude: 0.4
period: 24
lag: 6
pulse_servos: [0]
pulse_level: 0.3
train_periods: 10
