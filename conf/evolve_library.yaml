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
# Every turn in forward's dispatch order, under the recipe above. experiment=library_thesis_turn
# turns the 4-module body in the thesis's 2 → 1 → 3 with its own recipe (body_turns):
# docs/evolution.md, "One recipe per body".
turn_order: forward
body_turns: []
