# @package _global_
# Fig. 3.4–3.5, §3.2: recognition of self, three seeds.
# selfrep train-vision -m experiment=fig3_4_vision
hydra:
  sweeper:
    params:
      seed: 0,1,2
