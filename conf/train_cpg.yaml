# selfrep train-cpg: an FTDNN trained on a CPG wave, then run closed loop (thesis §5.2).
defaults:
  - train_cpg_schema
  - common/run_dirs
  - signal: travelling
  - brain: ftdnn
  - train: lm
  - _self_
  # one published setting in one file (conf/experiment/), e.g. experiment=fig5_6_length
  - experiment: null
  # after _self_, so that debug=tiny shrinks whatever came before it
  - debug: null
  - override hydra/job_logging: none

hydra:
  job:
    name: train-cpg

freerun:
  periods: 60
