# @package _global_
# Fig. 5.1 and 5.2: the FTDNN on the travelling wave, five seeds.
# selfrep train-cpg -m experiment=fig5_1_travelling
signal:
  name: travelling
hydra:
  sweeper:
    params:
      train.seed: 0,1,2,3,4
