# @package _global_
# selfrep evolve --library experiment=library_per_body: each stage body's turn evolved on
# the wave period and recipe that turned it fastest on the spot at seed 0 (docs/evolution.md,
# "One recipe per body"; docs/experiments.md, "A period per body"): the 3-module turn
# trained on a 12-tick wave and refined under pivot; the 4-module turn in the thesis's
# 2 → 1 → 3 with `selfrep evolve`'s recipe (as experiment=library_thesis_turn); the 5-module
# turn on an 8-tick wave, refined under pivot; the 6-module turn as the default library's.
# The walks stay as trained (24 ticks). Retraining only: its networks do not compose.
turn_order: thesis
body_turns:
  - modules: 3
    period: 12
    turn_fitness: {kind: spin, refine_kind: pivot}
    evolve: {refine_generations: 30, refine_starts: 2}
  - modules: 4
    turn_fitness: {kind: turn, refine_kind: pivot}
    evolve: {sigma0: 0.1, generations: 60, restarts: 6, refine_generations: 30, refine_starts: 2}
  - modules: 5
    period: 8
    turn_fitness: {kind: spin, refine_kind: pivot}
    evolve: {refine_generations: 30, refine_starts: 2}
