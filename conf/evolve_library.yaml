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

# Each of the four sub-networks is scored on two or three stage bodies per candidate, so
# the budget per sub-network is smaller than a single evolve's (docs/evolution.md).
evolve:
  generations: 10
  restarts: 2
  refine_generations: 10
