# @package _global_
# Fig. 5.6, §5.4: forward distance against the number of modules, three seeds each.
# selfrep manoeuvre -m experiment=fig5_6_length
camera_rate_hz: 0
hydra:
  sweeper:
    params:
      modules: 3,4,5,6
      seed: 0,1,2
