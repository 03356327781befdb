# @package _global_
# §3.4, §4.2 eq. 4.1: CMA-ES after training, forward and anticlockwise, two seeds.
# selfrep evolve -m experiment=evolution
hydra:
  sweeper:
    params:
      behaviour: forward,anticlockwise
      seed: 0,1
