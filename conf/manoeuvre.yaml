# selfrep manoeuvre: a trained genome drives a chain in PyBullet (thesis §5.3, §5.4).
defaults:
  - manoeuvre_schema
  - common/run_dirs
  - signal: travelling
  - brain: ftdnn
  - train: lm
  - body: cylinder
  - world: lateral
  - _self_
  # one published setting in one file (conf/experiment/), e.g. experiment=fig5_6_length
  - experiment: null
  - debug: null
  - override hydra/job_logging: none

hydra:
  job:
    name: manoeuvre
  callbacks:
    sweep_summary:
      _target_: selfrep_cli.jobs.sweep.ManoeuvreSweepSummary

behaviour: forward
modules: 4
iterations: 100
genome: null

# The genome trained when --genome is not given (servos and pulses follow the behaviour).
# In-phase waves (lag 0): the travelling wave comes from the dispatch order and lag
# (behaviour/manoeuvres.py). Bounded noise of 0.02 rad keeps networks of 3 or more servos
# on the trained cycle in closed loop (README, "What it measured").
signal:
  name: manoeuvre
  lag: 0
  noise: 0.02
