# DEMiR-CF developer entry points. `make help` lists them.
PY        ?= python3
VENV      := .venv
VPY       := $(VENV)/bin/python
STAMP     := $(VENV)/.installed

.PHONY: help setup check check-deep generate test lint fuzz faults mutate demo clean

help: ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  %-10s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet -e '.[dev]'
	touch $@

setup: $(STAMP) ## virtualenv and Python packages; finds TLC (TLA2TOOLS_JAR) and Java 11+
	@$(VPY) scripts/check_models.py --tools

check: setup ## SANY, then TLC on every job of spec/manifest.json, with coverage
	$(VPY) scripts/check_models.py $(CHECK_ARGS)

check-deep: setup ## make check plus the deep jobs of spec/manifest.json (an hour or more)
	$(VPY) scripts/check_models.py --deep $(CHECK_ARGS)

generate: $(STAMP) ## regenerate generated/ from spec/
	$(VPY) -m demircf generate

lint: $(STAMP) ## ruff over the Python code
	$(VPY) -m ruff check .
	$(VPY) -m ruff format --check .

test: setup ## lint, drift check, then pytest: SANY, the whole manifest under TLC, the Python tests
	$(VPY) -m ruff check .
	$(VPY) -m demircf generate --check
	$(VPY) -m pytest $(PYTEST_ARGS)

N ?= 2000
fuzz: $(STAMP) ## fuzz message orderings and faults with N examples (make fuzz N=2000)
	FUZZ_EXAMPLES=$(N) FUZZ_PROGRESS=1 $(VPY) -m pytest -q -s tests/test_fuzz_protocol.py

faults: N = 200
faults: $(STAMP) ## random fault-injection campaign of N runs over the CI scenarios (make faults N=200)
	$(VPY) -m demircf campaign --runs $(N) --jobs $(or $(JOBS),2) --out out/faults

mutate: $(STAMP) ## mutation testing (mutmut) of the runtime's decision code: killed, survived, equivalent per module
	$(VPY) scripts/mutate.py $(MUTATE_ARGS)

demo: $(STAMP) ## run the reference scenario (MTRP 3x10, R2 fails) in the simulator
	$(VPY) -m demircf run scenarios/reference.yaml --seed 1 --out out/demo
	@echo "make demo wrote out/demo/summary.json, out/demo/trace.jsonl and out/demo/paths.png"

clean: ## remove the virtualenv and caches
	rm -rf $(VENV) .pytest_cache .ruff_cache .hypothesis
