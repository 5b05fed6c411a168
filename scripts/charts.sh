#!/usr/bin/env bash
# Regenerates the benchmark charts in docs/bench/charts/ (the README shows some): the particle
# step against particle count, the accuracy sweep and the scenes against physics at every
# setting (bench sim), and every distance-field method's speed against error and error map
# (bench field). About ten minutes on two cores; the machine should be otherwise idle.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/bench/charts
cargo build --release --locked
rm -rf "$out"
./target/release/magmaflow bench sim --plot "$out" --particles 8192,32768,131072 \
  --scenes dam_break,column,hydrostatic,torricelli,conduction,ballistic > /dev/null
./target/release/magmaflow bench field --plot "$out" > /dev/null
ls "$out"
