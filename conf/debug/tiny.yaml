# @package _global_
# Makes any job tiny, for tests: a few epochs and a short free run.
train:
  epochs: 5
freerun:
  periods: 6
