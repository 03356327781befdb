# One venv in the repo; every target that runs code depends on it being set up.
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(VENV)/bin/pip
STAMP  := $(VENV)/.installed
RAY    := $(VENV)/.installed-ray

.PHONY: setup setup-ray test lint bench reproduce-figures clean

setup: $(STAMP)

# The optional Ray extra (evolve.backend=ray); the tests run the Ray back-end too.
setup-ray: $(RAY)

$(RAY): $(STAMP)
	$(PIP) install -q -e '.[ray]'
	touch $(RAY)

# torch first, pinned to the CPU wheel on this machine's disk: a looser pin pulls a CUDA build.
$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q torch==2.13.0
	$(PIP) install -q -e '.[dev]'
	touch $(STAMP)

test: setup setup-ray
	$(VENV)/bin/ruff check .
	$(VENV)/bin/pytest

lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

bench: setup
	$(PY) -m bench

# The thesis's figures from fresh runs on defaults; each run writes runs/<command>/<stamp>/,
# each sweep a sweep.md table and figures/sweep.png in its directory.
reproduce-figures: setup
	$(VENV)/bin/selfrep train-cpg                      # fig. 5.1, fig. 5.2 (travelling wave)
	$(VENV)/bin/selfrep train-cpg signal=mixture       # fig. 5.2 (eq. 5.1 mixture)
	$(VENV)/bin/selfrep manoeuvre -m behaviour=forward,backward,clockwise,anticlockwise  # §5.3
	$(VENV)/bin/selfrep manoeuvre -m behaviour=clockwise,anticlockwise pulse_servo=1,2,3  # which bend steers
	$(VENV)/bin/selfrep manoeuvre -m modules=3,4,5,6   # §5.4: distance against length
	$(VENV)/bin/selfrep manoeuvre -m world=lateral,anisotropic,isotropic  # friction models
	$(VENV)/bin/selfrep manoeuvre -m controller.feedback=commanded,measured  # what the brain is fed
	$(VENV)/bin/selfrep compare-lrn-mlp                # fig. 5.3: FTDNN against MLP and LRN
	$(VENV)/bin/selfrep train-vision                   # fig. 3.4-3.5: recognition of self
	$(VENV)/bin/selfrep evolve                         # §3.4, eq. 4.1: evolution after training
	$(VENV)/bin/selfrep evolve --behaviour anticlockwise  # §4.2: a turn by evolution
	$(VENV)/bin/selfrep replicate --stages 4           # §4.2 stages 1-4, fig. 4.8-4.14, fig. 5.6
	$(VENV)/bin/selfrep replicate --stages 4 --generations 2  # the population 1 -> 2 -> 4
	$(VENV)/bin/selfrep replicate --stages 4 brain.growth=retrain  # eq. 4.2 against retraining

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
