#!/usr/bin/env bash
# The study report in a headless browser (scripts/browser-check.sh): a small study's
# report.html is rendered by Chromium; every plot must be laid out with a non-zero size, the
# CDF must have one line per arm, the headline table every arm. EVGRID ($1), work dir $2.
set -u
EVGRID=$1
WORK=$2
HERE=tests/integration/study
rm -rf "$WORK" && mkdir -p "$WORK"
source "$(dirname "$0")/lib.sh"
sed 's/^replicates = 5/replicates = 3/' $HERE/tiny-study.toml > "$WORK/study.toml"
sed -i "s|^base = \"tiny.toml\"|base = \"$PWD/$HERE/tiny.toml\"|" "$WORK/study.toml"
"$EVGRID" study run "$WORK/study.toml" -o "$WORK/s" --jobs 2 > /dev/null 2>&1
check "the study ran" "[ -s '$WORK/s/report.html' ]"
bash scripts/browser-check.sh "$WORK/s/report.html" > "$WORK/dom.html" 2> "$WORK/browser.err"
check "Chromium rendered the report" "[ $? -eq 0 ] || { cat '$WORK/browser.err'; false; }"
plots=$(grep -o 'data-plots="[0-9]*"' "$WORK/dom.html" | grep -o '[0-9]*')
rendered=$(grep -o 'data-plots-rendered="[0-9]*"' "$WORK/dom.html" | grep -o '[0-9]*')
check "the page's script ran and found the plots ($plots)" "[ -n '$plots' ] && [ '$plots' -ge 5 ]"
check "every plot is laid out with a non-zero size ($rendered of $plots)" "[ '$rendered' = '$plots' ]"
check "no plot has a zero width" "! grep -q 'data-rendered=\"0x' '$WORK/dom.html'"
check "a strip plot of the tracking RMSE" "grep -q 'class=\"strip\" data-metric=\"controller.tracking.rmse_kw\"' '$WORK/dom.html'"
check "its dots: one per replicate and arm" "python3 -c \"
import re,sys; d=open('$WORK/dom.html').read()
i=d.index('data-metric=\\\"controller.tracking.rmse_kw\\\"'); svg=d[i:d.index('</svg>', i)]
n=svg.count('class=\\\"pt\\\"'); sys.exit(0 if n == 9 else print(n) or 1)
\""
for arm in uncontrolled rule_based rt_mpc; do
  check "the CDF has a line for $arm" "grep -q 'class=\"cdf-line\" data-arm=\"$arm\"' '$WORK/dom.html'"
done
finish
