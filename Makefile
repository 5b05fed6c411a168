# The two commands a newcomer runs (see README): `make play` and `make test`.
# Both install the missing system packages first (scripts/install-deps.sh), then build.

# Empty: the title screen. `make play LEVEL=levels/02_magma_cave.ron` plays one level.
LEVEL ?=

.PHONY: play test deps build charts

deps:
	@bash scripts/install-deps.sh

build: deps
	cargo build --release --locked

play: build
	cargo run --release --locked -- play $(LEVEL)

# CI=true: a test that needs the GPU adapter or Xvfb the deps step installed fails, rather than
# skipping, when there is none.
test: deps
	CI=true cargo test --locked --all-targets

# Regenerates the benchmark charts in docs/bench/charts/ (scripts/charts.sh, about ten minutes).
charts: deps
	bash scripts/charts.sh
