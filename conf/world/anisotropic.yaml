# Bullet's anisotropic friction (pyramid friction): μ across each module, μ scaled by
# `anisotropic_ratio` along it — the lateral model's 1.0 and 0.02, with no Python per step.
dt: 0.004166666666666667
solver_iterations: 10
gui: false
friction:
  model: anisotropic
  mu: 1.0
  anisotropic_ratio: 0.02
