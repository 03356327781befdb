# selfrep evolve --library: the sub-networks replication composes (eq. 4.2), each evolved on
# the stage bodies it drives (selfrep_cli/evolution/library.py).
defaults:
  - evolve_library_schema
  - common/run_dirs
  - signal: travelling
  - brain: ftdnn
  - train: lm
  - body: cylinder
  - world: lateral
  - _self_
  - experiment: null
  - debug: null
  - override hydra/job_logging: none

hydra:
  job:
    name: evolve-library

# The starting sub-networks, when --genomes is not given: trained as replicate trains them.
signal:
  name: subnet
  lag: 0
  noise: 0.02

# One network per stage body (brain.growth=retrain), so no body's turn is traded for
# another's; brain.growth=compose evolves eq. 4.2's four shared sub-networks instead.
brain:
  growth: retrain

# The turns are what replication needs (a scan on the spot); the walks stay as trained
# unless behaviours lists forward too. A turn is scored θ / (1 + 20·travel) in both phases
# (fitness kind spin), from σ0 = 0.2; docs/evolution.md says how these were chosen.
behaviours: [anticlockwise]
turn_fitness:
  kind: spin
  refine_kind: spin
evolve:
  sigma0: 0.2
  generations: 30
  restarts: 3
  refine_generations: 20
  refine_starts: 1
  # A library's sub-networks start from replicate's training: no fresh starts.
  fresh_starts: 0
# Each stage body's turn on the wave period and recipe that turned it fastest on the spot
# (docs/evolution.md, "One recipe per body"; docs/experiments.md, "A period per body"): the
# 3-module turn trained on a 12-tick wave and refined under pivot; the 4-module turn in the
# thesis's 2 → 1 → 3 with `selfrep evolve`'s recipe; the 5-module turn on an 8-tick wave,
# refined under pivot; the 6-module turn by the recipe above. The walks stay as trained (24
# ticks). Under brain.growth=retrain only (a composed brain runs one period, forward's
# order and one recipe). experiment=library_spin is the library before: every turn by the
# recipe above, on 24 ticks, in forward's order.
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
