#!/usr/bin/env bash
# Bless golden images: the one way to change tests/golden/.
#
# Runs the golden-image tests (they only compare, and write what they drew to
# target/tmp/golden/NAME.actual.png), then copies every actual image whose
# pixels are not the golden's over it, and prints what changed: each image
# with its count of pixels beyond tolerance and its diff image, and git's view
# of tests/golden/. Look at every changed PNG before committing it.
#
#   bash scripts/bless-golden.sh            # every golden test file
#   bash scripts/bless-golden.sh render_golden
set -euo pipefail
cd "$(dirname "$0")/.."
tests=("$@")
[ ${#tests[@]} -eq 0 ] && tests=(render_golden)
# Where the tests write (CARGO_TARGET_TMPDIR: under CARGO_TARGET_DIR when set).
out="${CARGO_TARGET_DIR:-target}/tmp/golden"
rm -rf "$out"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for t in "${tests[@]}"; do
  # Failing comparisons are what blessing is for: keep going.
  if ! cargo test --test "$t" -- --nocapture --test-threads 1 >>"$log" 2>&1; then
    if ! grep -q '^test result:' "$log"; then
      cat "$log" >&2
      echo "bless-golden: $t did not build or run; nothing blessed" >&2
      exit 1
    fi
  fi
done
grep '^golden ' "$log" || true
shopt -s nullglob
changed=0
for actual in "$out"/*.actual.png; do
  name=$(basename "$actual" .actual.png)
  golden="tests/golden/$name.png"
  if [ ! -e "$golden" ]; then
    echo "bless-golden: NEW      $golden"
  elif cmp -s "$actual" "$golden"; then
    continue
  else
    line=$(grep "^golden $name:" "$log" | tail -n1 || true)
    echo "bless-golden: CHANGED  $golden (${line:+${line#golden $name: }}${line:-size changed or not compared})"
    [ -e "$out/$name.diff.png" ] && echo "bless-golden:          diff: $out/$name.diff.png"
  fi
  cp "$actual" "$golden"
  changed=$((changed + 1))
done
echo "bless-golden: $changed image(s) written"
git status --short -- tests/golden
