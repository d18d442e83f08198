#!/usr/bin/env bash
# Fails when a dependency would be compiled with other features in the
# `--no-default-features` test build than in the default one. Each such crate
# (and everything above it) is then built twice, which costs CI minutes; the
# fix is to list it, with the default build's features, in Cargo.toml's
# "Build-time only" dev-dependencies (host crates under [build-dependencies]).
set -euo pipefail
cd "$(dirname "$0")/.."
features() {
  cargo tree "$@" --prefix none -f '{p} [{f}]' -e normal,dev,build |
    sed 's/ (\*)//; s/ (proc-macro)//' | grep -v '^pnp-sketch ' | sort -u
}
extra=$(comm -13 <(features) <(features --no-default-features))
if [ -n "$extra" ]; then
  echo "check-feature-unify: the --no-default-features build would compile these with other features:" >&2
  echo "$extra" >&2
  exit 1
fi
echo "check-feature-unify: ok (the headless build reuses the default build's dependencies)"
