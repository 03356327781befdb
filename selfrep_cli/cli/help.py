"""The help texts of `selfrep` and its commands (`selfrep COMMAND --help`)."""

APP = (
    "Self-replicating modular robots after Dutta (2007): CPG-trained time-delay networks, "
    "PyBullet bodies, MCAP logs you can replay in Foxglove. Every run writes "
    "runs/<command>/<stamp>/ with log.mcap, figures/, summary.json and its outputs."
)

TRAIN_CPG = """Train the FTDNN on a CPG wave (thesis §5.2), then run it closed loop and judge it.

Writes log.mcap, figures/mse.png (fig. 5.1), figures/freerun.png (fig. 5.2),
genome.json and summary.json, and prints what the free run did.

Overrides after the options, e.g.:

  selfrep train-cpg signal=mixture

  selfrep train-cpg signal.servos=3 brain.hidden=8 train.epochs=500

  selfrep train-cpg train=adam            (train: lm | adam | lbfgs)

  selfrep train-cpg -m train.seed=0,1,2   (one run directory per seed)

Config groups: signal (travelling | mixture | turn), brain (ftdnn),
train (lm | adam | lbfgs), debug (tiny). See every knob with --cfg job.
"""

MANOEUVRE = """Drive a cylinder chain in PyBullet with a trained genome (thesis §5.3, §5.4).

The network's outputs are dispatched to the servos in the behaviour's order (thesis
numbering, 1 = tail-end servo: forward 1→3→2, backward 3→1→2, turns 2→1→3 with a
constant pulse on the head joint, servo 3; pulse_servo=1 is §5.3's literal servo,
which does not steer here). Writes log.mcap (3D scene for Foxglove),
figures/path.png, genome.json and summary.json, and prints the metres and degrees per
100 iterations beside the thesis's.

  selfrep manoeuvre --behaviour forward

  selfrep manoeuvre --behaviour anticlockwise --iterations 300

  selfrep manoeuvre -m modules=3,4,5,6          (forward for 3 to 6 modules)

  selfrep manoeuvre world=isotropic             (world: lateral | anisotropic | isotropic)

  selfrep manoeuvre --genome runs/manoeuvre/<stamp>/genome.json --behaviour backward

  selfrep manoeuvre --behaviour anticlockwise pulse_servo=1   (§5.3's servo 1: the tail joint)
"""

EVOLVE = """Evolve a trained genome's weights with CMA-ES, scored in physics (thesis §3.4, eq. 4.1).

Starts from --genome or a genome trained as manoeuvre trains it, samples candidates
around its weights (pycma, small sigma0: "bounded stochasticity"), scores each with the
rollout `selfrep manoeuvre` replays, and keeps the best. Forward and backward are scored
by signed progress minus drift, the turns by heading change minus centre-of-mass travel.
Rollouts run on a pool of worker processes (one per core), or on Ray. Every generation
is checkpointed: --resume RUN_DIR continues a stopped run to the same result. Writes
genome.json (the evolved genome), start_genome.json, generations.csv, figures/
(fitness, paths, free run), summary.json and log.mcap.

  selfrep evolve

  selfrep evolve --behaviour anticlockwise

  selfrep evolve --generations 60 evolve.population=16 evolve.sigma0=0.02

  selfrep evolve evolve.backend=ray             (pip install -e '.[ray]' first)

  selfrep evolve evolve.backend=ray evolve.ray_address=HEAD:6379   (a running cluster)

  selfrep evolve --resume runs/evolve/<stamp>

  selfrep manoeuvre --genome runs/evolve/<stamp>/genome.json   (replay the result)
"""

REPLICATE = """Self-replication (thesis §4.2): see a spare module, home, dock, grow from 3 to 6
modules, split into two copies that carry the genome.

A 3-module organism finds spare modules that a factory presents, with its head camera
and the Gaussian classifier of train-vision (trained first, in this world, unless
--classifier is given); it scans in discrete turns, homes forward, and docks when its
head touches one; with other organisms about it turns away from what its stereo
optical-flow cue says is near (obstacle_cue=false: off). Its brain grows by eq. 4.2
from 2- and 3-servo sub-networks. At six
modules it splits at the middle servo; with --generations 2 both copies replicate
again. Writes log.mcap (every organism in 3D, events, camera frames), figures/
(timeline, paths, distance per stage), stages.csv, organisms/<name>/genome.json and
summary.json. Exit status 1 if a stage runs out of its time budget.

  selfrep replicate --stages 4

  selfrep replicate --stages 4 --generations 2

  selfrep replicate --stages 4 brain.growth=retrain      (a whole network per stage)

  selfrep replicate --stages 2 sensing=oracle            (true positions: debugging)

  selfrep replicate --classifier runs/train-vision/<stamp>/classifier.json --live
"""

EVALUATE = """Rebuild the thesis's evaluation from runs' logs: selfrep evaluate [RUN_DIR ...].

Reads each run's log.mcap (a log cut off by a crash is read as far as it goes, with a
warning), recomputes MSE curves, free-run verdicts, the network comparison, metres and
degrees per 100 iterations, distance against length, fitness curves, replication
outcomes and vision accuracy from the logged channels, and writes REPRODUCTION.md (each
thesis claim beside ours, a verdict and the runs it came from), tables/*.csv and
figures/. Without run directories: the latest reproduction, or else the newest run of
each command under runs/.

  selfrep evaluate

  selfrep evaluate runs/manoeuvre/<stamp> runs/train-cpg/<stamp>

  selfrep evaluate runs/reproduction/<stamp>/runs --report runs/reproduction/<stamp>
"""

COMPARE = """Does the FTDNN keep oscillating where an MLP and a recurrent network do not? (§5.2)

Trains the FTDNN, an MLP (no delay line) and a layered recurrent network (8 hidden,
Bayesian regularisation, 50 epochs) on a single-servo wave, travelling waves for 2 and
3 servos and the eq. 5.1 mixture, over 10 seeds; runs each closed loop for 60 periods
and judges it with train-cpg's measure; drives the 4-module body with each 3-servo
controller. Writes table.md/table.csv, runs.csv, figures/ and log.mcap.

  selfrep compare-lrn-mlp

  selfrep compare-lrn-mlp compare.seeds=3 compare.datasets=[mixture]

  selfrep compare-lrn-mlp compare.networks=[ftdnn,lrn] compare.physics=false
"""

TRAIN_VISION = """Train the head camera's recognition of self (thesis §3.2): render, segment,
classify.

Renders scenes of a spare module, distractors and nothing from the head camera,
segments them (grey, smoothed histogram, threshold, largest region, its nearest object),
describes the region (compactness, central, normalised and Hu moments) and fits a
Gaussian Bayes classifier. Writes classifier.json, figures/confusion.png, figures/samples.png,
summary.json (held-out accuracy, bearing error) and log.mcap.

  selfrep train-vision

  selfrep train-vision camera.width=128 camera.height=128 vision.scenes_per_class=400

  selfrep train-vision vision.threshold=otsu     (below-background | otsu | adaptive)
"""
