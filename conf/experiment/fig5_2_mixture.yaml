# @package _global_
# Fig. 5.2: the FTDNN on the eq. 5.1 mixture, five seeds.
# selfrep train-cpg -m experiment=fig5_2_mixture
defaults:
  - override /signal: mixture
hydra:
  sweeper:
    params:
      train.seed: 0,1,2,3,4
