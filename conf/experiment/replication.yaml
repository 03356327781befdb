# @package _global_
# §4.2 stages 1–4, fig. 4.8–4.14: replication to fission, two seeds.
# selfrep replicate -m experiment=replication
# The thesis's figure has its own hand-placed world (conf/factory/thesis.yaml).
defaults:
  - override /factory: thesis
stages: 4
# eq. 4.2 as the thesis writes it: sub-networks composed, trained for each run.
brain:
  growth: compose
genomes: null
# The thesis's eye judges the largest region only (§3.2), and reads no lamp: the thesis's
# robot carries none (the colony's eye judges three and reads the lamps, docs/physics.md).
eye_regions: 1
eye: thesis
hydra:
  sweeper:
    params:
      seed: 0,1
