method: lbfgs
epochs: 200
