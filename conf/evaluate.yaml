# selfrep evaluate: the thesis's evaluation rebuilt from runs' logs, and REPRODUCTION.md.
defaults:
  - evaluate_schema
  - common/run_dirs
  - _self_
  - override hydra/job_logging: none

hydra:
  job:
    name: evaluate

runs: []
