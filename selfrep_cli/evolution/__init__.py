"""Tuning a trained brain in physics: fitness (eq. 4.1), CMA-ES, evaluation back-ends,
checkpoints."""
