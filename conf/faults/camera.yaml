# Gaussian pixel noise of σ 8 grey levels (of 0–255) on every picture the eye judges.
dock_failure: 0.0
camera_noise: 8.0
servo_noise_rad: 0.0
