#!/bin/sh
# Regenerates the tables, data and figures of docs/reproduction.md (the
# prose between the generated blocks is kept). It retrains the network to
# draw its training curve, so it takes a little while.
set -e
cd "$(dirname "$0")/.."
cargo run --release -- experiment docs --dir docs
# Every study figure of docs/etann.md, from the CLI (a few minutes).
sh docs/etann-studies.sh > docs/etann-studies.md
