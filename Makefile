# The two set-up commands for a fresh clone are `make demo` and `make test`; each creates .venv
# when it is missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo reproduce closed-loop test lint typecheck pytest fuzz map map-town01 benchmark clean

$(STAMP): pyproject.toml setup.py src/planner/_kernels.c
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev,ray]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m model.demo --out artifacts

# The paper's experiment at its size and junction (10,000 scenarios at CARLA Town01 junction 278;
# 3-5 minutes on 2 cores):
# artifacts/reproduce/report.md. Re-running resumes the dataset (anew after a planner change).
reproduce: $(STAMP)
	$(BIN)/python -m model.reproduce --out artifacts/reproduce

# Relevance in use (docs/closed_loop.md): our extended-feature model trained on 10,000 scenarios
# at Town01 junction 278, then 200 closed-loop episodes per filter there (15-35 minutes on
# 2 cores): artifacts/closed_loop/runs/report.md. Re-running resumes the dataset and episodes.
CL := artifacts/closed_loop
closed-loop: $(STAMP)
	$(BIN)/python -m counterfactual.generate --map town01 --junction 278 --scenarios 10000 \
	    --seed 7 --out $(CL)/data --workers 2
	$(BIN)/python -m model.train --data $(CL)/data --out $(CL)/model --features extended \
	    --no-compile
	$(BIN)/python -m counterfactual.closed_loop --map town01 --junction 278 --episodes 200 \
	    --seed 1 --filter all --filter model:0.1 --filter topk:3 --filter distance:match \
	    --filter oracle:0.1 --model $(CL)/model --out $(CL)/runs --workers 2

test: $(STAMP) lint typecheck pytest

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

typecheck: $(STAMP)
	$(BIN)/mypy src

pytest: $(STAMP)
	$(BIN)/pytest -q

# A longer fuzz run of the inputs (tests/fuzz, docs/inputs.md): RELEVANCE_FUZZ_CASES is a
# percentage of the CI run's cases (1000: ten times as many, some 10 minutes on 2 cores).
RELEVANCE_FUZZ_CASES ?= 1000
fuzz: $(STAMP)
	RELEVANCE_FUZZ_CASES=$(RELEVANCE_FUZZ_CASES) $(BIN)/pytest tests/fuzz -q -s

benchmark: $(STAMP)
	$(BIN)/pytest benchmarks --benchmark -q

# Rebuild the built-in map from its plain-XML sources (the committed .net.xml is the result).
map: $(STAMP)
	cd maps/town01_t && ../../$(BIN)/netconvert --node-files town01_t.nod.xml \
	    --edge-files town01_t.edg.xml -o town01_t.net.xml --no-turnarounds true \
	    --offset.disable-normalization true --junctions.internal-link-detail 20 \
	    --output.street-names false --no-warnings true

# Re-import CARLA's Town01 (maps/town01/Town01.xodr, MIT, see maps/town01/LICENSE) into the
# committed maps/town01/town01.net.xml; the import writes the same bytes every time.
map-town01: $(STAMP)
	$(BIN)/python -m planner.maps import-opendrive maps/town01/Town01.xodr --out maps/town01

clean:
	rm -rf $(VENV) artifacts .pytest_cache .mypy_cache .ruff_cache
