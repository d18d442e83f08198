#!/usr/bin/env bash
# Regenerates the README gallery (docs/gallery/*.png) from assets/ with
# `pnp-sketch render`, the same renderer as the editor's PNG export.
#   bash scripts/gallery.sh
# PNP_SKETCH_BIN=path/to/pnp-sketch uses an already built binary instead.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -n "${PNP_SKETCH_BIN:-}" ]]; then
    bin=$PNP_SKETCH_BIN
else
    cargo build --quiet --release --no-default-features --bin pnp-sketch
    bin=target/release/pnp-sketch
fi
out=docs/gallery
mkdir -p "$out"
render() { # name asset [flags...]
    local name=$1 asset=$2
    shift 2
    "$bin" render "assets/$asset" -o "$out/$name.png" "$@"
    echo "$out/$name.png"
}
render example            example.json                    --width 1200
render mickey             mickey.json                     --width 800 --no-polygon
render mickey-control     mickey.json                     --width 800 --normals
render figure6-mlr        figure6-mlr-one-normal.json     --width 1000 --comparison --normals
render figure8-m4pt       figure8-m4pt-one-normal.json    --width 1000 --comparison --normals
render figure10-uneven    figure10-uneven-edges.json      --width 1000 --comparison --normals
render figure10-refined-normals figure10-uneven-edges.json --width 1000 --refined-normals
render figure10-normal-consistent figure10-uneven-edges.json --width 1000 --refined-normals --average normal-consistent
render figure10-combs     figure10-m4pt.json              --width 1000 --comparison --comb --no-polygon
render figure10-fair-combs figure10-fair.json             --width 1000 --comparison --comb --no-polygon
render corners           corners.json                    --width 1000 --normals
