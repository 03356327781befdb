# Plain Coulomb friction, the same in every direction: the control case.
dt: 0.004166666666666667
solver_iterations: 10
gui: false
friction:
  model: isotropic
  mu: 0.5
