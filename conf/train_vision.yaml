# selfrep train-vision: the head camera's recognition of self (thesis §3.2, fig. 3.4–3.5).
defaults:
  - train_vision_schema
  - common/run_dirs
  - _self_
  # one published setting in one file (conf/experiment/), e.g. experiment=fig5_6_length
  - experiment: null
  - override hydra/job_logging: none

hydra:
  job:
    name: train-vision

seed: 0
camera:
  width: 128
  height: 128
  fov_deg: 60.0
vision:
  # the eye's seed is the run's: replicate's eye at vision.seed N is train-vision's at --seed N
  seed: ${seed}
  threshold: below_background
  scenes_per_class: 400
  held_out: 0.3
