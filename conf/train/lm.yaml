# Levenberg–Marquardt, with MATLAB trainlm's μ schedule (the thesis's training function).
method: lm
epochs: 200
