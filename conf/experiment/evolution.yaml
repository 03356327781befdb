# @package _global_
# §3.4, §4.2 eq. 4.1, §5.3: CMA-ES after training, every manoeuvre, seeds 0–4.
# selfrep evolve -m experiment=evolution
hydra:
  sweeper:
    params:
      behaviour: forward,backward,clockwise,anticlockwise
      seed: 0,1,2,3,4
