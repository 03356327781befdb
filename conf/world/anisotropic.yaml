# Bullet's anisotropic friction: μ scaled by `anisotropic_ratio` along each module.
dt: 0.004166666666666667
solver_iterations: 10
gui: false
friction:
  model: anisotropic
  mu: 0.5
  anisotropic_ratio: 0.02
