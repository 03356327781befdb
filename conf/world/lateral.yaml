# Low contact μ plus an explicit lateral friction force per module (docs/physics.md).
dt: 0.004166666666666667
solver_iterations: 10
gui: false
friction:
  model: lateral
  contact_mu: 0.02
  lateral_mu: 1.0
  v0: 0.05
