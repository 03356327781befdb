# @package _global_
# Fig. 5.4–5.5, §5.3: the four manoeuvres of the 4-module body, three seeds each.
# selfrep manoeuvre -m experiment=fig5_4_manoeuvres
camera_rate_hz: 0
hydra:
  sweeper:
    params:
      behaviour: forward,backward,clockwise,anticlockwise
      seed: 0,1,2
