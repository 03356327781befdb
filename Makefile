# One venv in the repo; every target that runs code depends on it being set up.
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip
STAMP  := $(VENV)/.installed
RAY    := $(VENV)/.installed-ray

.PHONY: setup setup-ray test test-fast fuzz lint bench reproduce-figures reproduce-quick reproduction lock clean

# Elsewhere than this machine, point pip at a CPU-only index for torch, e.g.
#   make setup TORCH_INDEX=https://download.pytorch.org/whl/cpu
TORCH_INDEX ?=
TORCH := torch==2.13.0 $(if $(TORCH_INDEX),--index-url $(TORCH_INDEX),)

setup: $(STAMP)

# The optional Ray extra (evolve.backend=ray, and Hydra sweeps on Ray: hydra/launcher=ray);
# the tests run both. The official Hydra Ray launcher goes in without its dependencies: it
# pins cloudpickle<3, which joblib 1.6 (the joblib launcher's) refuses, and boto3, which only
# its AWS launcher uses; its local launcher runs on the Ray and Hydra here (tested).
setup-ray: $(RAY)

$(RAY): $(STAMP)
	$(PIP) install -q -c requirements.lock -e '.[ray]'
	$(PIP) install -q --no-deps hydra-ray-launcher==1.2.2
	touch $(RAY)

# torch first, pinned to the CPU wheel on this machine's disk: a looser pin pulls a CUDA build.
# Then the locked environment, then selfrep itself (its dependencies are all in the lock).
# The Python the venv is made from: the range the dependencies publish wheels for
# (selfrep_cli/python_check.py says what to do on another).
PYTHON ?= python3

$(STAMP): pyproject.toml requirements.lock
	@$(PYTHON) selfrep_cli/python_check.py
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q $(TORCH)
	$(PIP) install -q -r requirements.lock
	$(PIP) install -q --no-deps -e '.[dev,rl]'
	touch $(STAMP)

# Remake requirements.lock from a clean venv (after changing pyproject's dependencies).
lock:
	rm -rf .venv-lock
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/pip install -q --upgrade pip
	.venv-lock/bin/pip install -q $(TORCH)
	.venv-lock/bin/pip install -q -e '.[dev,rl]'
	{ sed -n '1,4p' requirements.lock; .venv-lock/bin/pip freeze --exclude-editable | grep -v '^torch=='; } > requirements.lock.new
	mv requirements.lock.new requirements.lock
	rm -rf .venv-lock

# Everything, over both cores (what CI runs): a few minutes; the slowest tests are listed
# at the end, so where the time goes is in every CI log.
test: setup setup-ray
	$(VENV)/bin/ruff check .
	$(VENV)/bin/pytest -n 2 --dist loadgroup --durations=25

# The everyday tier: no test over a few seconds, about a minute in all.
test-fast: setup
	$(VENV)/bin/pytest -n 2 --dist loadgroup -m "not slow"

# The property-based suite at 100 examples a test (CI runs 12): tens of minutes.
fuzz: setup
	HYPOTHESIS_PROFILE=fuzz $(VENV)/bin/pytest -n 2 --hypothesis-show-statistics tests/test_robustness.py

lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

bench: setup
	$(PY) -m bench

# The thesis's evaluation from fresh runs: every job at defaults over several seeds (each
# figure's setting is one conf/experiment/ file), then `selfrep evaluate` over their logs.
# Everything lands in runs/reproduction/<stamp>/ (runs/reproduction/latest points at it):
# REPRODUCTION.md, figures/, tables/, and the runs themselves under runs/.
REPRO    := runs/reproduction/$(shell date +%Y-%m-%d_%H-%M-%S)
SELFREP  := $(VENV)/bin/selfrep
# Where each sweep's runs go: joblib on this machine's cores, or LAUNCHER=ray: the official
# Hydra Ray launcher on the cluster RAY_ADDRESS names (or a local Ray; make setup-ray).
LAUNCHER ?= joblib
ifeq ($(LAUNCHER),ray)
PARALLEL := hydra/launcher=ray_cluster
else
PARALLEL := hydra/launcher=joblib hydra.launcher.n_jobs=2
endif

# Each job of a reproduction is a target of its own (its runs under $(REPRO)/runs/<job>/, a
# stamp $(REPRO)/done/<job> when it has run), so `make -j` runs the jobs that do not
# depend on each other at once and nothing waits for a job it does not need: only the
# colonies that replicate with the freshly evolved library wait for it. JOBS=2 (the default)
# runs two jobs at once, so a single-run job fills a core a sweep leaves idle (the full form's
# wall time here: docs/experiments.md and each report's header); the longest jobs
# (evolve's sweep, then the library the colonies wait for) come first in each form's list,
# so nothing long starts last. On a Ray cluster (LAUNCHER=ray) a larger JOBS spreads more.
JOBS ?= 2
LIBRARY = $(REPRO)/runs/library/library
FULL := evolve library train-cpg-travelling train-cpg-mixture manoeuvres length \
	length-fixed-step turn-thesis-reading pulse-servo friction feedback compare vision \
	replicate replicate-evolved replicate-generations colony replicate-retrain
QUICK := evolve colony train-cpg-travelling train-cpg-mixture manoeuvres length \
	length-fixed-step turn-thesis-reading compare vision replicate replicate-generations

# The full form: every job at defaults over its seeds.
FULL_train-cpg-travelling := train-cpg -m experiment=fig5_1_travelling $(PARALLEL)
FULL_train-cpg-mixture := train-cpg -m experiment=fig5_2_mixture $(PARALLEL)
FULL_manoeuvres := manoeuvre -m experiment=fig5_4_manoeuvres $(PARALLEL)
FULL_length := manoeuvre -m experiment=fig5_6_length $(PARALLEL)
FULL_length-fixed-step := manoeuvre -m experiment=fig5_6_length_fixed_step $(PARALLEL)
FULL_turn-thesis-reading := manoeuvre -m experiment=turn_thesis_reading $(PARALLEL)
FULL_pulse-servo := manoeuvre -m behaviour=clockwise,anticlockwise pulse_servo=1,2,3 camera_rate_hz=0 $(PARALLEL)
FULL_friction := manoeuvre -m world=lateral,anisotropic,isotropic camera_rate_hz=0 $(PARALLEL)
FULL_feedback := manoeuvre -m controller.feedback=commanded,measured camera_rate_hz=0 $(PARALLEL)
FULL_compare := compare-lrn-mlp experiment=fig5_3_networks
FULL_vision := train-vision -m experiment=fig3_4_vision $(PARALLEL)
FULL_evolve := evolve -m experiment=evolution
FULL_library := evolve --library
FULL_replicate := replicate -m experiment=replication $(PARALLEL)
FULL_replicate-evolved := replicate -m experiment=replication --genomes $(LIBRARY) brain.growth=retrain $(PARALLEL)
FULL_replicate-generations := replicate -m experiment=replication generations=2 $(PARALLEL)
FULL_colony := replicate -m experiment=colony seed=0,1,2,3,4 --genomes $(LIBRARY) $(PARALLEL)
FULL_replicate-retrain := replicate --stages 4 genomes=null

# The quick form: one seed each (the colony at three generations, seed 0; the shipped
# replication library instead of one evolved here; the networks compared at one seed).
ONE := seed=0
QUICK_train-cpg-travelling := train-cpg -m experiment=fig5_1_travelling train.seed=0
QUICK_train-cpg-mixture := train-cpg -m experiment=fig5_2_mixture train.seed=0
QUICK_manoeuvres := manoeuvre -m experiment=fig5_4_manoeuvres $(ONE) $(PARALLEL)
QUICK_length := manoeuvre -m experiment=fig5_6_length $(ONE) $(PARALLEL)
QUICK_length-fixed-step := manoeuvre -m experiment=fig5_6_length_fixed_step $(ONE) $(PARALLEL)
QUICK_turn-thesis-reading := manoeuvre -m experiment=turn_thesis_reading $(ONE) $(PARALLEL)
QUICK_compare := compare-lrn-mlp experiment=fig5_3_networks compare.seeds=1
QUICK_vision := train-vision -m experiment=fig3_4_vision $(ONE)
QUICK_evolve := evolve -m experiment=evolution behaviour=forward,clockwise,anticlockwise $(ONE)
QUICK_replicate := replicate -m experiment=replication $(ONE) $(PARALLEL)
QUICK_replicate-generations := replicate -m experiment=replication generations=2 $(ONE) $(PARALLEL)
QUICK_colony := replicate -m experiment=colony $(ONE) $(PARALLEL)

# A replication that runs out of time exits 1 with its report; it is a result, so its sweep
# runs the other seeds, the reproduction goes on, and evaluate counts it.
MAY_RUN_OUT := replicate replicate-evolved replicate-generations colony replicate-retrain

# The stamps hold the epoch second the job began (done/<job>.began) and ended (done/<job>):
# evaluate reports the jobs' wall times from them (summary.json, timing.jobs).
$(REPRO)/done/%:
	@mkdir -p $(REPRO)/runs $(REPRO)/done
	@date +%s > $@.began
	$(SELFREP) $($(FORM)_$*) --out $(REPRO)/runs/$* $(if $(filter $*,$(MAY_RUN_OUT)),|| [ $$? -eq 1 ])
	@date +%s > $@

$(REPRO)/done/replicate-evolved $(REPRO)/done/colony: $(if $(filter FULL,$(FORM)),$(REPRO)/done/library)

# The jobs of a form (FORM=FULL or QUICK), then the report over their logs.
reproduction: $(foreach job,$($(FORM)),$(REPRO)/done/$(job))
	$(SELFREP) evaluate $(REPRO)/runs --report $(REPRO) $(EVALUATE)

reproduce-figures: setup
	$(MAKE) --no-print-directory -j$(JOBS) reproduction FORM=FULL REPRO=$(REPRO) EVALUATE=results=docs/results.md
	@echo "reproduction report: $(REPRO)/REPRODUCTION.md (and docs/results.md)"

# A first look: every claim of the report from one seed each, the same REPRODUCTION.md with
# a header that says so and which claims it cannot judge over seeds.
reproduce-quick: setup
	$(MAKE) --no-print-directory -j$(JOBS) reproduction FORM=QUICK REPRO=$(REPRO) EVALUATE=quick=true
	@echo "quick reproduction report: $(REPRO)/REPRODUCTION.md (docs/results.md is left as it is)"

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
