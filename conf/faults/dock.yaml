# One touch in ten fails to latch; the organism feels it, backs off and comes in again.
dock_failure: 0.1
camera_noise: 0.0
servo_noise_rad: 0.0
