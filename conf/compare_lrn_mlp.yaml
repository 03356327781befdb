# selfrep compare-lrn-mlp: FTDNN against an MLP and a layered recurrent network (§3.3, §5.2).
defaults:
  - compare_schema
  - common/run_dirs
  - signal: travelling
  - train: lm
  - _self_
  # one published setting in one file: experiment=fig5_6_length (conf/experiment/)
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
