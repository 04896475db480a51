# tissuegrowth: the two commands a newcomer needs are `make sweep` and `make test`.
# Each installs what it is missing first.

CARGO ?= cargo
BIN := target/release/tissuegrowth
SCENES := $(sort $(wildcard experiments/scenes/*.yaml))

.PHONY: all build sweep test lint bench clean

all: build

build:
	$(CARGO) build --release --locked

# The main job: every scene of the paper's experiments, one summary each.
sweep: build
	@mkdir -p results
	@set -e; for scene in $(SCENES); do \
	  echo "== $$scene"; \
	  $(BIN) run $$scene | tee results/$$(basename $$scene .yaml).txt; \
	done

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --locked --all-targets -- -D warnings

# The test command of the README and of CI: formatting, lints, every Rust test, and a
# check that the benchmarks still build (they are run with `make bench`, not timed here).
test: lint
	$(CARGO) test --locked
	$(CARGO) bench --locked --no-run

bench:
	$(CARGO) bench --locked --bench step

clean:
	$(CARGO) clean
	rm -rf results
