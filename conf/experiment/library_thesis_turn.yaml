# @package _global_
# selfrep evolve --library experiment=library_thesis_turn: the 4-module body's turn dispatched
# in the thesis's 2 → 1 → 3 and evolved as `selfrep evolve` evolves its turns (explored by
# θ − 0.5·travel, then refined on the spot under pivot, tightening, from the two best
# exploring runs); neither change alone turned it on the spot. The other bodies turn by
# `spin` on the 24-tick wave, as experiment=library_spin's (the defaults also give the 3- and
# 5-module turns their own faster waves: docs/evolution.md, "One recipe per body").
# Both apply under brain.growth=retrain only; replicate --genomes DIR/library runs the result.
turn_order: thesis
body_turns:
  - modules: 4
    turn_fitness: {kind: turn, refine_kind: pivot}
    evolve: {sigma0: 0.1, generations: 60, restarts: 6, refine_generations: 30, refine_starts: 2}
