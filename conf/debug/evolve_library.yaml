# @package _global_
# Makes `selfrep evolve --library` tiny, for tests: brief training, short rollouts, one
# generation of four exploring and one refining per sub-network.
train:
  epochs: 20
freerun:
  periods: 6
genome_attempts: 1
iterations: 10
evolve:
  population: 4
  generations: 1
  refine_generations: 1
  restarts: 1
# The 4-module body's own recipe, at the sizes above.
body_turns:
  - modules: 4
    turn_fitness: {kind: turn, refine_kind: pivot}
