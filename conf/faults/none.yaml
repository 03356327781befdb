# No faults: every touch latches, pictures are as rendered, servos hold their targets.
dock_failure: 0.0
camera_noise: 0.0
servo_noise_rad: 0.0
