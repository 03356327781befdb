# selfrep evolve: CMA-ES on a trained genome's weights, scored in physics (thesis §3.4, eq. 4.1).
defaults:
  - evolve_schema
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
    name: evolve

behaviour: forward
modules: 4
iterations: 100
genome: null

# The starting genome, when none is given: trained as manoeuvre trains it (in phase; the
# dispatch makes the travelling wave).
signal:
  name: evolve
  lag: 0
  noise: 0.02

# Exploring CMA-ES runs from the trained genome in 6 shares of 10 generations, then two that
# refine, from the two best exploring runs' bests in turn (turns: the turn kept on the spot;
# walks: straight); a start no candidate has beaten in 4 shares hands the rest to a freshly
# trained start.
# docs/evolution.md: how these were chosen.
# The values are evolve.* and fitness.* in `--cfg job` (their defaults live with the
# settings: selfrep_cli/evolution/settings.py and fitness.py).
