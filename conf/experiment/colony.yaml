# @package _global_
# A colony: three generations (1 → 2 → 4 → 8) in a world laid out by rule, two seeds.
# selfrep replicate -m experiment=colony
stages: 4
generations: 3
hydra:
  sweeper:
    params:
      seed: 0,1
