# DEMiR-CF developer entry points. `make help` lists them.
PY        ?= python3
VENV      := .venv
VPY       := $(VENV)/bin/python
STAMP     := $(VENV)/.installed
TLA_STAMP := $(VENV)/.tla-path

.PHONY: help setup check check-liveness generate test lint fuzz faults demo clean

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  %-10s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet -e '.[dev]'
	touch $@

$(TLA_STAMP): scripts/install-tla-checker.sh | $(STAMP)
	scripts/install-tla-checker.sh > $@.tmp && mv $@.tmp $@

setup: $(STAMP) $(TLA_STAMP) ## virtualenv, Python packages and the pinned model checker

check: setup ## model-check every spec model in spec/manifest.json (TLC too when TLA2TOOLS_JAR is set)
	$(VPY) scripts/check_models.py --tla "$$(cat $(TLA_STAMP))"

check-liveness: setup ## the liveness checks of spec/manifest.json (slow: see spec/README.md)
	$(VPY) scripts/check_models.py --tla "$$(cat $(TLA_STAMP))" --only live

generate: setup ## regenerate generated/ from spec/
	$(VPY) -m demircf generate

lint: setup ## ruff over the Python code
	$(VPY) -m ruff check .
	$(VPY) -m ruff format --check .

test: setup ## lint, drift check, model checking, mutants and the Python tests
	$(VPY) -m ruff check .
	$(VPY) -m demircf generate --check
	TLA_BIN="$$(cat $(TLA_STAMP))" $(VPY) -m pytest $(PYTEST_ARGS)

N ?= 2000
fuzz: setup ## fuzz message orderings and faults with N examples (make fuzz N=2000)
	FUZZ_EXAMPLES=$(N) FUZZ_PROGRESS=1 $(VPY) -m pytest -q -s tests/test_fuzz_protocol.py

faults: N = 200
faults: $(STAMP) ## random fault-injection campaign of N runs over the CI scenarios (make faults N=200)
	$(VPY) -m demircf campaign --runs $(N) --jobs $(or $(JOBS),2) --out out/faults

demo: setup ## run the reference scenario (MTRP 3x10, R3 fails) in the simulator
	$(VPY) -m demircf run scenarios/reference.yaml --seed 1 --out out/demo
	@echo "make demo wrote out/demo/summary.json, out/demo/trace.jsonl and out/demo/paths.png"

clean: ## remove the virtualenv and caches
	rm -rf $(VENV) .pytest_cache .ruff_cache .hypothesis
