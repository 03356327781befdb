# The thesis's cylinder module (§4.1, §5.1): light, homogeneous, no bounce; one-axis servos
# swivelling in the ground plane within ±0.5 rad (§4.4).
module:
  radius: 0.03
  length: 0.1
  mass: 0.2
  restitution: 0.0
  colour: [0.85, 0.55, 0.15, 1.0]
servo:
  axis: [0.0, 0.0, 1.0]
  lower: -0.5
  upper: 0.5
  max_velocity: 2.0
  max_force: 2.0
  p_gain: 10.0
  acceleration: -1.0
gap: 0.004
