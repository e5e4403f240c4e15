#!/bin/bash
# End-to-end: a synthetic results directory with bad files -> //eval:aggregate -> every
# table and figure exists, and the bad files are reported, not counted; index.md links every
# table and figure, and only files that exist; the warnings of a one-seed report and of mixed
# budgets; several results directories, and a run two of them hold differently.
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
         heatmap.csv profiles.csv diagnostics.csv runs.csv index.md \
         iqm.png iqm.svg learning_curves.png learning_curves.svg poi.png poi.svg \
         profiles.png profiles.svg \
         tsne_di.png tsne_di.svg tsne_ode.png tsne_ode.svg tsne_cartpole.png tsne_cartpole.svg \
         heatmap_di.png heatmap_ode.png heatmap_cartpole.png \
         diagnostics_di.png diagnostics_ode.png diagnostics_cartpole.png; do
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

# index.md: the budget, 4 seeds a cell, no warning; it links every file it names, which exist,
# and every table and figure written
index="${out}/index.md"
grep -qx "# Report on 36 runs: 3 envs × 3 methods" "${index}" || fail "index.md: no title"
grep -q "3 files skipped, listed in \[skipped.txt\](skipped.txt)). No warnings." "${index}" \
  || fail "index.md: no source line"
grep -q "^Every run whose config parsed: learning_starts 1000, total_steps 20000, eval_every 5000, eval_episodes 2" \
  "${index}" || fail "index.md: no budget"
grep -qx "| di | 4 (0–3) | 4 (0–3) | 4 (0–3) |" "${index}" || fail "index.md: no seeds table"
grep -q "^36 runs carry training diagnostics (in diagnostics.csv); 0 runs have none" \
  "${index}" || fail "index.md: no diagnostics count"
links=$(grep -o '](\([^)]*\))' "${index}" | sed 's/^](\(.*\))$/\1/' | sort -u)
for link in ${links}; do [[ -s "${out}/${link}" || "${link}" == warnings.txt ]] || fail "index.md links missing ${link}"; done
for f in "${out}"/*.md "${out}"/*.csv "${out}"/*.txt "${out}"/*.png; do
  name=$(basename "${f}")
  [[ "${name}" == index.md ]] && continue
  grep -qx "${name}" <<< "${links}" || fail "index.md does not link ${name}"
done
# every .md table says what produced it under its title
for f in aer.md iqm.md poi.md representation.md; do
  sed -n 3p "${out}/${f}" | grep -q "^\*Runs:\* learning_starts 1000, total_steps 20000, eval_every 5000, eval_episodes 2 · .* · 4 seeds (0–3) per env × method" \
    || fail "${f}: no runs line under the title: $(sed -n 3p "${out}/${f}")"
done

# one seed: the IQM's interval is the point, and the report says so
one="${TEST_TMPDIR}/one"
"${make_synthetic}" --out="${one}" --envs=di --methods=DR --seeds=1 --z_samples=0 2> /dev/null
"${aggregate}" --results="${one}" --out="${TEST_TMPDIR}/one_out" --bootstrap_reps=100 \
  --plots=false 2> "${TEST_TMPDIR}/one.txt" || { cat "${TEST_TMPDIR}/one.txt"; exit 1; }
grep -q "^warning: IQM, POI and performance profiles of DR rest on 1 seed per env (fewer than 3)" \
  "${TEST_TMPDIR}/one.txt" || fail "no one-seed warning on stderr"
grep -q "rest on 1 seed per env" "${TEST_TMPDIR}/one_out/warnings.txt" || fail "no one-seed warning in warnings.txt"
grep -q "^- IQM, POI and performance profiles of DR rest on 1 seed" "${TEST_TMPDIR}/one_out/index.md" \
  || fail "no one-seed warning in index.md"
grep -q "^Not drawn: " "${TEST_TMPDIR}/one_out/index.md" || fail "--plots=false: figures listed"

# two directories, the second with seed 4 at another budget: read as one, with a warning naming
# the runs that differ
late="${TEST_TMPDIR}/late"
"${make_synthetic}" --out="${late}" --envs=di,ode,cartpole --methods=DR,DMA,DMA*-SH \
  --first_seed=4 --seeds=1 --learning_starts=500 --z_samples=0 2> /dev/null
"${aggregate}" --results="${results},${late}" --out="${TEST_TMPDIR}/two_out" \
  --bootstrap_reps=100 --tsne_max_points=0 --plots=false 2> "${TEST_TMPDIR}/two.txt" \
  || { cat "${TEST_TMPDIR}/two.txt"; exit 1; }
grep -q "read 45 complete runs from ${results}, ${late}; 3 files skipped" "${TEST_TMPDIR}/two.txt" \
  || fail "two directories: $(head -1 "${TEST_TMPDIR}/two.txt")"
grep -q "^warning: runs on di differ in budget, .*: learning_starts 500 (di / DR seed 4; di / DMA seed 4; di / DMA\*-SH seed 4) against learning_starts 1000 (di / DR seeds 0–3;" \
  "${TEST_TMPDIR}/two.txt" || fail "no mixed-budget warning: $(cat "${TEST_TMPDIR}/two.txt")"
grep -q "runs on cartpole differ in budget" "${TEST_TMPDIR}/two_out/warnings.txt" \
  || fail "no mixed-budget warning in warnings.txt"
grep -q "budgets differ within an env (index.md, Warnings)" "${TEST_TMPDIR}/two_out/aer.md" \
  || fail "aer.md does not say its budgets differ"

# a directory with the same runs counts them once; one with another run of a seed is refused,
# naming both files, before anything is written
cp -r "${late}" "${TEST_TMPDIR}/late_copy"
"${aggregate}" --results="${late},${TEST_TMPDIR}/late_copy" --out="${TEST_TMPDIR}/copy_out" \
  --bootstrap_reps=100 --plots=false 2> "${TEST_TMPDIR}/copy.txt" \
  || { cat "${TEST_TMPDIR}/copy.txt"; exit 1; }
grep -q "read 9 complete runs .*, 9 runs held alike by two directories counted once" \
  "${TEST_TMPDIR}/copy.txt" || fail "identical copies: $(head -1 "${TEST_TMPDIR}/copy.txt")"
other="${TEST_TMPDIR}/other"
"${make_synthetic}" --out="${other}" --envs=di --methods=DR --first_seed=4 --seeds=1 \
  --learning_starts=2000 --z_samples=0 2> /dev/null
set +e
"${aggregate}" --results="${late},${other}" --out="${TEST_TMPDIR}/dup_out" --plots=false \
  2> "${TEST_TMPDIR}/dup.txt"
rc=$?
set -e
[[ "${rc}" == 2 ]] || fail "a run held differently by two directories: exit ${rc}, want 2"
grep -q "run (di, DR, seed 4) is in both '${late}/di__DR__seed4.runresult.pb' and '${other}/di__DR__seed4.runresult.pb', and they differ" \
  "${TEST_TMPDIR}/dup.txt" || fail "duplicate error does not name both files: $(cat "${TEST_TMPDIR}/dup.txt")"
[[ ! -e "${TEST_TMPDIR}/dup_out" ]] || fail "a refused report wrote ${TEST_TMPDIR}/dup_out"
echo "PASS"
