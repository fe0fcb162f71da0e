# Entry points for a fresh machine (see README.md): `make run` (the main job: the quick
# expert-versus-RL experiment), `make test` (the whole suite), `make test-fast` (without the
# tests marked slow: trainings, long rollouts, kill-and-resume), and `make demo` (one expert
# rollout as a GIF).
# Each creates .venv at the repo root on first use and re-installs only when pyproject.toml changes.
# --no-compile: pip does not byte-compile every installed module (torch, ray and torchrl hold
# thousands); Python compiles the ones a run imports on first import. On the 2-core AMD EPYC VM
# this cut the install from 183 s to 76 s (docs/results.md, "Set-up, the main job and the Ray backend").
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed-dev
CONFIG ?= experiments/configs/quick.yaml
export SDL_VIDEODRIVER ?= dummy
export SDL_AUDIODRIVER ?= dummy
export MPLBACKEND ?= Agg

.PHONY: run demo test test-fast

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --no-compile --upgrade pip
	$(VENV)/bin/python -m pip install --quiet --no-compile -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/python -m experiments.run $(CONFIG) --jobs 2

demo: $(STAMP)
	$(VENV)/bin/python -m experiments.demo --out results/demo

test: $(STAMP)
	$(VENV)/bin/python -m pytest -q -n 2

test-fast: $(STAMP)
	$(VENV)/bin/python -m pytest -q -n 2 -m "not slow"
