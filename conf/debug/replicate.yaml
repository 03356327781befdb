# @package _global_
# Makes `selfrep replicate` quick for tests: a small classifier training set (the tests give
# trained sub-networks with --genomes).
vision:
  scenes_per_class: 60
