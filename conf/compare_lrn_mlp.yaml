# selfrep compare-lrn-mlp: FTDNN against an MLP and a layered recurrent network (§3.3, §5.2).
defaults:
  - compare_schema
  - common/run_dirs
  - signal: travelling
  - train: lm
  # the 4-module body each 3-servo controller drives, and its world
  - body: cylinder
  - world: lateral
  - _self_
  # one published setting in one file (conf/experiment/), e.g. experiment=fig5_6_length
  - experiment: null
  - debug: null
  - override hydra/job_logging: none

hydra:
  job:
    name: compare-lrn-mlp

freerun:
  periods: 60

compare:
  seeds: 10
  networks: [ftdnn, mlp, lrn]
  datasets: [single, travelling2, travelling3, mixture]
  lrn_hidden: 8
  lrn_method: br
  lrn_epochs: 50
  physics: true
  physics_iterations: 100
  workers: 2
