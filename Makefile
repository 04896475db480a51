# tissuegrowth: the two commands a newcomer needs are `make sweep` and `make test`.
# Each installs what it is missing first.

CARGO ?= cargo
PYTHON ?= python3
BIN := target/release/tissuegrowth
VENV := .venv
# The error-map manifest is run by `fit` (against the data below) instead of `run`.
FIT_MANIFEST := experiments/bioscaffold-error-map.yaml
FIT_DATA := --data experiments/data/bidan-synthetic-areas.csv --interface experiments/data/bidan-synthetic-interface.csv
# The paper's experiments, and the made-up pores that are not star-shaped (scheme: curve,
# about 10 s; their figure is fig_outlines.png).
MANIFESTS := $(filter-out $(FIT_MANIFEST),$(sort $(wildcard experiments/*.yaml))) experiments/outlines/non-star.yaml
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all build deps sweep synthetic-data figures movies fit-real fit-real-coverage report charts stability auto-cost length-grids plan-check bdf-compare nightly slurm-test test lint pytest bench time-big-sweep kill-test-big clean

all: build

# HDF5's C library (with its high-level part, for netCDF dimension scales) from
# Debian's packages, when it is not there yet.
deps:
	@dirs=$$(pkg-config --libs-only-L hdf5 2>/dev/null | sed 's/-L//g'); \
	if ! pkg-config --exists hdf5 2>/dev/null || [ -z "$$(find $$dirs -maxdepth 1 -name 'libhdf5_hl.so' 2>/dev/null)" ]; then \
	  echo "make: installing Debian's libhdf5-dev and pkg-config"; \
	  $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq libhdf5-dev pkg-config; \
	fi

# The Python side (h5py, xarray, h5netcdf, pytest), pinned, in a virtual environment.
$(VENV)/.installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q -r requirements.txt
	touch $@

build: deps
	$(CARGO) build --release --locked

# The main job: every manifest of the paper's experiments, one HDF5 file each in
# results/ (runs already there are reused; JOBS=N to choose the worker count).
sweep: build
	@mkdir -p results
	@set -e; for manifest in $(MANIFESTS); do \
	  echo "== $$manifest"; \
	  $(BIN) run $$manifest $(if $(JOBS),-j $(JOBS)); \
	done
	@echo "== $(FIT_MANIFEST) (fit of A and D to experiments/data/)"
	$(BIN) fit $(FIT_MANIFEST) $(FIT_DATA) $(if $(JOBS),-j $(JOBS))

# Remake the shipped synthetic measurements: the truth runs, then seeded noise.
synthetic-data: build $(VENV)/.installed
	@mkdir -p results
	$(BIN) run experiments/data/bidan-synthetic-truth.yaml -o results/bidan-synthetic-truth.h5 --quiet
	$(VENV)/bin/python scripts/make_synthetic_data.py results/bidan-synthetic-truth.h5

# Figures of the paper from the sweep's files, as PNGs in results/figures/.
figures: $(VENV)/.installed
	@set -e; for script in scripts/fig_*.py; do $(VENV)/bin/python $$script; done

# Animations of the paper's scenes, a GIF per run in results/figures/movies/: the interface
# coloured by cell density over time (scripts/movies.py; a few runs of each manifest). A
# manifest whose result file is not there yet is run first.
MOVIES := circle-validation cosine-trench polygon-pores bioscaffold-pores outlines/non-star
movies: build $(VENV)/.installed
	@set -e; for m in $(MOVIES); do \
	  f=results/$$(basename $$m).h5; [ -f $$f ] || $(BIN) run experiments/$$m.yaml --quiet; \
	  $(VENV)/bin/python scripts/movies.py $$f; \
	done

# The model fitted to the 41 real scaffold pores of experiments/data/scaffold-pores/
# (docs/fitting.md, "Real scaffold pores"): fitted on day 7, day 14 held out and predicted,
# then the fitted model run for its fronts, and the figures fig_fit_real_*.png. A few
# minutes on two cores; `make report` then includes the estimates.
FIT_REAL := experiments/fit/scaffold-pores.yaml
FIT_REAL_DATA := --data experiments/data/scaffold-pores/areas.csv --interface experiments/data/scaffold-pores/interface.csv
fit-real: build $(VENV)/.installed
	@mkdir -p results
	@set -e; start=$$(date +%s.%N); \
	$(BIN) fit $(FIT_REAL) $(FIT_REAL_DATA) -o results/scaffold-pores-fit.h5 --quiet $(if $(JOBS),-j $(JOBS)); \
	$(VENV)/bin/python scripts/fit_real.py manifest results/scaffold-pores-fit.h5 results/scaffold-pores-fit-estimate.yaml; \
	$(BIN) run results/scaffold-pores-fit-estimate.yaml --quiet; \
	$(VENV)/bin/python scripts/fit_real.py figures results/scaffold-pores-fit.h5 results/scaffold-pores-fit-estimate.h5 --since $$start
	$(VENV)/bin/python scripts/splice_results.py results/fit-real.md

# Recovery and coverage of that analysis on synthetic data made on the same 41 outlines
# (tests/fit_real_coverage.rs: 20 seeded replicates, 33 min on two cores on 2026-12-25, an hour before):
# results/fit-real-coverage.md, spliced into docs/fitting.md.
fit-real-coverage: build
	$(CARGO) test --release --locked --test fit_real_coverage -- --ignored --nocapture
	$(PYTHON) scripts/splice_results.py results/fit-real-coverage.md

# The reproduction table, computed from the sweep's files: results/report.md.
report: $(VENV)/.installed
	$(VENV)/bin/python scripts/report.py

# Work-precision charts and observed orders (experiments/accuracy/): every method on a
# grid ladder for three scenes, one run at a time and computed afresh, so that wall times
# are this binary's and not shared cores'.
ACCURACY := $(sort $(wildcard experiments/accuracy/*.yaml))
charts: build $(VENV)/.installed
	@mkdir -p results
	@set -e; for m in $(ACCURACY); do \
	  echo "== $$m"; $(BIN) run $$m -j 1 --quiet --force; \
	done
	$(VENV)/bin/python scripts/charts.py
	$(VENV)/bin/python scripts/splice_results.py results/accuracy.md

# Stability maps (experiments/stability/): where each method fails over D, the step as
# a multiple of its stability limit and the grid; and the concave-only law's flicker.
# Runs that fail are the point (status 1); an error of the tool (status 2) fails the
# target, and so does a stated finding that no longer holds (scripts/stability_maps.py).
STABILITY := $(sort $(wildcard experiments/stability/*.yaml))
stability: build $(VENV)/.installed
	@mkdir -p results
	@set -e; for m in $(STABILITY); do \
	  echo "== $$m"; rc=0; out=$$($(BIN) run $$m --quiet) || rc=$$?; \
	  echo "$$out" | grep -v '^failures'; \
	  [ $$rc = 0 ] || [ $$rc = 1 ] || { echo "run failed with status $$rc"; exit 1; }; \
	done
	$(VENV)/bin/python scripts/stability_maps.py

# `scheme: auto` (experiments/auto/, tolerance 1e-3 mm) against the fixed choices of
# the paper manifests, both one run at a time and computed afresh (a resumed run would
# keep the wall time of the binary that made it): results/auto-cost.md. A run that fails,
# or a result of the table that no longer holds (scripts/auto_cost.py), fails the target.
AUTO_NAMES := circle-validation cosine-trench polygon-pores cosine-length-sweep bioscaffold-pores
auto-cost: build $(VENV)/.installed
	@mkdir -p results/auto-cost
	@set -e; for n in $(AUTO_NAMES); do \
	  echo "== $$n: fixed, then auto"; \
	  out=$$($(BIN) run experiments/$$n.yaml -o results/auto-cost/fixed-$$n.h5 -j 1 --quiet --force); \
	  echo "$$out" | grep 'sweep time'; \
	  out=$$($(BIN) run experiments/auto/$$n.yaml -o results/auto-cost/auto-$$n.h5 -j 1 --quiet --force); \
	  echo "$$out" | grep 'sweep time'; \
	done
	@set -e; out=$$($(BIN) run experiments/auto/reference-length-sweep.yaml -o results/auto-cost/reference-length-sweep.h5 --quiet); \
	echo "$$out" | grep 'sweep time'
	$(VENV)/bin/python scripts/auto_cost.py
	$(VENV)/bin/python scripts/splice_results.py results/auto-cost.md

# What the length sweep needs of `auto` at six of its D: the largest interface error on
# each grid of its ladder, of what it returns and of the fixed choice, against 16896
# cells; and at all 31 D what one solve of the cheapest grid within the tolerance costs
# (experiments/auto/length-sweep-*.yaml): results/length-grids.md. The runs whose wall
# times the budget compares are computed afresh (--force), the references resumed.
length-grids: build $(VENV)/.installed
	@mkdir -p results/length-grids
	@set -e; for m in truth:auto/length-sweep-truth every-truth:auto/length-sweep-every-truth \
	  grids:auto/length-sweep-grids -every:auto/length-sweep-every-grid \
	  -fixed:cosine-length-sweep -auto:auto/cosine-length-sweep; do \
	  name=$${m%%:*}; force=; case $$name in -*) name=$${name#-}; force=--force;; esac; \
	  echo "== $${m#*:}"; \
	  out=$$($(BIN) run experiments/$${m#*:}.yaml -o results/length-grids/$$name.h5 -j 1 --quiet $$force); \
	  echo "$$out" | grep 'sweep time'; \
	done
	$(VENV)/bin/python scripts/length_grids.py
	$(VENV)/bin/python scripts/splice_results.py results/length-grids.md

# How close `plan`'s cost estimate comes to the measured cost: the paper's manifests and
# experiments/auto/, one run at a time, against it: results/plan-check.md.
plan-check: build $(VENV)/.installed
	$(VENV)/bin/python scripts/plan_check.py $(MANIFESTS) $(sort $(wildcard experiments/auto/*.yaml))
	$(VENV)/bin/python scripts/splice_results.py results/plan-check.md

# Speed against a method-of-lines solve of the same right-hand side: scipy's BDF on a
# NumPy port of kt's Hamilton–Jacobi front (checked against the binary first) and
# tissuegrowth's own runs, cosine at D = 1, 256 cells, L(100) to 1e-6 mm, one at a time:
# results/bdf-compare.md (REPEATS=3 for the medians the docs quote).
bdf-compare: build $(VENV)/.installed
	@mkdir -p results
	$(VENV)/bin/python scripts/bdf_compare.py --repeats $(or $(REPEATS),1) --out results/bdf-compare
	$(VENV)/bin/python scripts/splice_results.py results/bdf-compare.md

# The unattended check: the short manifests of experiments/nightly/, recomputed, then
# `tissuegrowth check` on each file with the bound its `# check-bound:` line states.
# Appends to results/nightly/summary-<date>.txt; fails if any check fails.
NIGHTLY := $(sort $(wildcard experiments/nightly/*.yaml))
nightly: build
	@mkdir -p results/nightly
	@summary=results/nightly/summary-$$(date -u +%F).txt; status=0; \
	echo "== nightly $$(date -u +%FT%TZ), $$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" >> $$summary; \
	for m in $(NIGHTLY); do \
	  n=$$(basename $$m .yaml); bound=$$(sed -n 's/^# check-bound: *//p' $$m); \
	  $(BIN) run $$m -o results/nightly/$$n.h5 --force --quiet > /dev/null || status=1; \
	  out=$$($(BIN) check results/nightly/$$n.h5 --max-cell-error $${bound:-1e-8} 2>&1); rc=$$?; \
	  echo "$$out" | tee -a $$summary; [ $$rc = 0 ] || status=1; \
	done; \
	echo "nightly summary: $$summary"; exit $$status

# A real single-node Slurm on localhost: install, start, submit the array and merge
# jobs `tissuegrowth slurm` writes, wait (bounded), check the merged file, stop.
slurm-test: build
	TISSUEGROWTH_BIN=$(CURDIR)/$(BIN) bash scripts/slurm-e2e.sh

lint: deps
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --locked --all-targets -- -D warnings

# The test command of the README and of CI: formatting, lints (which also compile the
# benchmarks; they are run with `make bench`, never timed here), every Rust test, and
# the Python tests of the HDF5 files written by the release binary.
test: lint $(VENV)/.installed
	$(CARGO) test --locked
	$(CARGO) build --release --locked
	TISSUEGROWTH_BIN=$(CURDIR)/$(BIN) $(VENV)/bin/pytest -q -rs tests/python

# The kernel benchmarks, and their table in docs/performance.md (results/bench.md).
bench: deps $(VENV)/.installed
	$(CARGO) bench --locked --bench step
	$(CARGO) bench --locked --bench sweep
	$(CARGO) bench --locked --bench curve
	$(VENV)/bin/python scripts/bench_table.py
	$(VENV)/bin/python scripts/splice_results.py results/bench.md

# Issue 17's large sweep (5000 runs; BIG=experiments/timing/big-sweep-20k.yaml for 20 000)
# end to end: wall time, the share spent writing, peak RSS, then `check` and `merge` of its
# file, each with the load average (docs/performance.md, "Large sweeps").
BIG ?= experiments/timing/big-sweep.yaml
time-big-sweep: build
	bash scripts/time_big_sweep.sh $(BIG) $(BIN)

# kill -9 at three seeded-random moments of the 20 000-run sweep (two while computing, one
# while the result file is written from the journal), each followed by the same command:
# no finished run lost, the file always a valid one, the resumed file bitwise equal to an
# uninterrupted run's (scripts/kill_test.py; KILL_SEED=N for other moments). A few minutes
# and about 5 GB in $$TMPDIR; not run by CI (docs/performance.md, "kill -9 during the sweep").
KILL_BIG ?= experiments/timing/big-sweep-20k.yaml
kill-test-big: build $(VENV)/.installed
	$(VENV)/bin/python scripts/kill_test.py $(KILL_BIG) --bin $(BIN)

clean:
	$(CARGO) clean
	rm -rf results $(VENV)
