#!/usr/bin/env bash
# The committed docs/results.md and eval/reproduction/tables/*.csv are what
# //eval/reproduction:report writes from the committed ledger.
set -euo pipefail
report=$1
src="$TEST_SRCDIR/ctxrl"
workspace="$TEST_TMPDIR/workspace"
mkdir -p "$workspace/docs" "$workspace/eval/reproduction/ledger"
cp -L "$src/docs/results.md" "$workspace/docs/"
for item in grid.txtpb paper_table2.txtpb oracle.txtpb ledger tables; do
  [ -e "$src/eval/reproduction/$item" ] && cp -rL "$src/eval/reproduction/$item" "$workspace/eval/reproduction/"
done
"$report" --workspace="$workspace" --check
