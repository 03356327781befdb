# Each servo settles off its target by σ 0.02 rad, drawn afresh every control tick.
dock_failure: 0.0
camera_noise: 0.0
servo_noise_rad: 0.02
