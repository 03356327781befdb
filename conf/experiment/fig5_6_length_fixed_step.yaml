# @package _global_
# Fig. 5.6, §5.4 at a fixed phase step: the dispatch lag 1/N of a period (fig5_6_length)
# gives a 4-module body a 120° step between servos and a 6-module one 72°, so the ratio of
# their distances measures the lag rule as much as the length. Here every body dispatches
# at a third of a period (the 4-module body's step), so only the length differs.
# selfrep manoeuvre -m experiment=fig5_6_length_fixed_step
controller:
  lag_periods: 0.33333333
camera_rate_hz: 0
hydra:
  sweeper:
    params:
      modules: 4,6
      seed: 0,1,2
