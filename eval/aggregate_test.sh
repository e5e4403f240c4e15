#!/bin/bash
# End-to-end: a synthetic results directory with bad files -> //eval:aggregate -> every
# table and figure exists, and the bad files are reported, not counted.
set -euo pipefail

make_synthetic="$1"
aggregate="$2"
results="${TEST_TMPDIR}/results"
out="${TEST_TMPDIR}/out"
mkdir -p "${results}"

"${make_synthetic}" --out="${results}" --envs=di,ode,cartpole --methods=DR,DMA,DMA*-SH \
  --seeds=4 --z_samples=60 --with_bad_files
"${aggregate}" --results="${results}" --out="${out}" --bootstrap_reps=500 \
  2> "${TEST_TMPDIR}/stderr.txt" || { cat "${TEST_TMPDIR}/stderr.txt"; exit 1; }
cat "${TEST_TMPDIR}/stderr.txt"

fail() { echo "FAIL: $*"; exit 1; }

for f in aer.csv aer.md iqm.csv iqm.md poi.csv poi.md learning_curves.csv \
         representation.csv representation.md tsne.csv warnings.txt skipped.txt \
         iqm.png iqm.svg learning_curves.png learning_curves.svg poi.png poi.svg \
         tsne_di.png tsne_di.svg tsne_ode.png tsne_ode.svg tsne_cartpole.png tsne_cartpole.svg; do
  [[ -s "${out}/${f}" || "${f}" == warnings.txt ]] || fail "missing or empty ${f}"
done

# 3 envs x 3 methods x 4 seeds complete runs; the three bad files are reported
grep -q "read 36 complete runs" "${TEST_TMPDIR}/stderr.txt" || fail "wrong run count"
grep -q "corrupt.runresult.pb: corrupt" "${out}/skipped.txt" || fail "corrupt file not reported"
grep -q "truncated.runresult.pb: " "${out}/skipped.txt" || fail "truncated file not reported"
grep -q "di__DR__seed98.runresult.pb: partial" "${out}/skipped.txt" || fail "partial run not reported"
# no bad run leaked into the tables: every AER cell has 4 seeds
if awk -F, 'NR > 1 && $6 != 4' "${out}/aer.csv" | grep -q .; then fail "a cell has != 4 seeds"; fi
# PNGs are PNGs, SVGs are SVGs
head -c 8 "${out}/iqm.png" | od -An -c | grep -q "P   N   G" || fail "iqm.png is not a PNG"
grep -q "<svg" "${out}/iqm.svg" || fail "iqm.svg is not an SVG"
echo "PASS"
