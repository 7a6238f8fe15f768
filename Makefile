# sp7-drake: `make demo` and `make test` work on a fresh machine (they create .venv first).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup demo test bench clean

$(STAMP): pyproject.toml requirements.lock
	@echo "== setup 1/3: a virtual environment in $(VENV)"
	$(PYTHON) -m venv $(VENV)
	@echo "== setup 2/3: pip itself"
	$(BIN)/pip install --quiet --upgrade pip
	@echo "== setup 3/3: the pinned packages (requirements.lock; Drake is the largest, ~1-3 min)"
	$(BIN)/pip install --progress-bar on -c requirements.lock -e '.[test]'
	touch $(STAMP)
	@echo "== setup done"

setup: $(STAMP)

demo: $(STAMP)
	@echo "== demo: the twin on the tunnel_pitch scenario (the first run compiles its kernels, ~1-2 min)"
	$(BIN)/sp7 simulate --scenario tunnel_pitch --out outputs/demo --html outputs/demo/replay.html

test: $(STAMP)
	@echo "== test: the whole suite on every core (pytest-xdist; ~7 min on 2 cores)"
	$(BIN)/python -m pytest -p no:cacheprovider -n auto --dist worksteal

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_mca.py
	$(BIN)/python benchmarks/bench_batch.py
	$(BIN)/python benchmarks/bench_kinematics.py
	$(BIN)/python benchmarks/bench_workspace.py
	$(BIN)/python benchmarks/bench_plant.py
	$(BIN)/python benchmarks/bench_twin.py
	$(BIN)/python benchmarks/bench_replay.py
	$(BIN)/python benchmarks/bench_mpc.py
	$(BIN)/python benchmarks/bench_readers.py
	$(BIN)/python benchmarks/bench_autotune.py
	$(BIN)/python benchmarks/bench_sweep.py

clean:
	rm -rf $(VENV) outputs
