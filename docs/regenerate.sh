#!/bin/sh
# Regenerates the tables, data and figures of docs/reproduction.md (the
# prose between the generated blocks is kept). Takes about a minute: it
# retrains the network to draw its training curve.
set -e
cd "$(dirname "$0")/.."
cargo test --release --test tests experiments::regenerate_docs -- --ignored --nocapture
