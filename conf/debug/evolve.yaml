# @package _global_
# Makes `selfrep evolve` tiny, for tests: a briefly trained start, short rollouts, two
# generations of four exploring and two refining.
train:
  epochs: 20
freerun:
  periods: 6
genome_attempts: 1
iterations: 20
evolve:
  population: 4
  generations: 2
  refine_generations: 2
  restarts: 2
