# selfrep replicate: see, home, dock, grow from 3 to 6 modules, split (thesis §4.2, stages 1–4).
defaults:
  - replicate_schema
  - common/run_dirs
  - signal: travelling
  - brain: ftdnn
  - train: lm
  - body: cylinder
  - world: lateral
  # where the spare modules are presented: conf/factory/. A ring laid out from the seed
  # and --generations, with stock for the whole colony; factory=thesis is the thesis's
  # hand-placed two-generation figure (experiment=replication uses it).
  - factory: ring
  # what goes wrong in the world: conf/faults/ (none, dock, camera, servo)
  - faults: none
  - _self_
  # one published setting in one file (conf/experiment/), e.g. experiment=fig5_6_length
  - experiment: null
  - debug: null
  - override hydra/job_logging: none

hydra:
  job:
    name: replicate

stages: 4
generations: 1
sensing: camera
classifier: null
# The organism's networks: `evolved` is the library shipped in selfrep_cli/genomes/evolved/
# (one network per stage body, its turns evolved on the spot by `selfrep evolve --library`),
# null trains them for this run (cached per configuration), or a directory (--genomes DIR).
genomes: evolved

# retrain: one network per stage body (the shipped library's); compose: eq. 4.2's 2- and
# 3-servo sub-networks shared between bodies (experiment=replication, the thesis's figure).
brain:
  growth: retrain

# Networks trained here (genomes=null, or missing from a directory) are trained as manoeuvre
# trains its genomes: in phase (the dispatch makes the travelling wave), with bounded noise
# that keeps them on their cycle closed loop.
signal:
  name: subnet
  lag: 0
  noise: 0.02
