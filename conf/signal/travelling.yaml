# Out-of-phase sine waves, each servo a quarter period behind the one before (thesis §3.3).
name: travelling
shape: sine
servos: 2
amplitude: 0.4
period: 24
lag: 6
train_periods: 10
