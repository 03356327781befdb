# @package _global_
# Run directories for every subcommand: runs/<subcommand>/<stamp>/. Microseconds in the
# stamp keep two runs started in the same second apart.
hydra:
  run:
    dir: runs/${hydra.job.name}/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweep:
    dir: runs/${hydra.job.name}/${now:%Y-%m-%d_%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  job:
    chdir: false
