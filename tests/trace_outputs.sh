#!/bin/sh
# The plots and the report of rollsim trace as a reader gets them (issue 12
# item 10), parsed from the files: report.md states the final model at its
# top (effect, T_s, every e_i with a standard error); summary.json carries
# the standard errors (e_se beside e, effect_params_se beside
# effect_params); residual.svg, acf.svg and spectrum.svg show the residual
# before and after; no legend entry is empty; mse_vs_T.svg's tick labels are
# numbers clear of its y label, in engineering notation when tiny.
# Uses $BUILD/rollsim (BUILD=build/host or build/asan).
BUILD=${BUILD:-build/host}
R="$BUILD/rollsim"
T=$(mktemp -d /tmp/trace_outputs.XXXXXX)
trap 'rm -rf "$T"' EXIT
. tests/support/checks.sh
# result STATUS DESCRIPTION: STATUS 0 passes
result() { if [ "$1" -eq 0 ]; then ok; else bad "trace_outputs.sh: $2"; fi; }

"$R" synth --preset poly5_ic1 --effect coulomb_friction=0.05 --phi0 -1.12,1.02,-0.7 \
    --duration 1.5 --out-prefix "$T/rig" >/dev/null 2>&1 &&
    "$R" trace --log "$T/rig1.csv" --log "$T/rig2.csv" --holdout "$T/rig3.csv" --out "$T/tr" \
        --candidates coulomb_friction,quadratic_damping >"$T/trace.out" 2>&1
result $? "trace runs: $(tail -n 1 "$T/trace.out")"
D=$T/tr

# --- report.md: the final model first ---------------------------------------
head -n 30 "$D/report.md" | awk '
    NR <= 3 && /^## Final model$/ { top = 1 }
    top && /^- \*\*coulomb_friction\*\* .*coulomb_Nm = [0-9.e-]+ \+- [0-9.e-]+$/ { effect = 1 }
    top && /^T = 0\.[0-9]+ s / { T = 1 }
    top && /^\| e[0-9] \(.*\) \| -?[0-9.e+-]+ \| [0-9.e+-]+ \|$/ { e++ }
    END { exit !(top && effect && T && e == 7) }'
result $? "report.md opens with the final model: the effect with its standard error, T, e0..e6 each with one"

# --- summary.json: the standard errors --------------------------------------
awk '
    function count(s,    n) { n = gsub(/-?[0-9][0-9.e+-]*/, "", s); return n }
    /^  "e": \[/ { e = count($0) }
    /^  "e_se": \[/ { se = $0; n_se = count(se); bad_se = ($0 ~ /null|nan/) }
    /^  "effect_params": \{"coulomb_Nm": [0-9.e-]+\}/ { params = 1 }
    /^  "effect_params_se": \{"coulomb_Nm": [0-9.e-]+\}/ { params_se = 1 }
    /"se": \{"coulomb_Nm": [0-9.e-]+\}/ { kept_se = 1 }
    END { exit !(e == 7 && n_se == 7 && !bad_se && params && params_se && kept_se) }' \
    "$D/summary.json"
result $? "summary.json: e_se, seven finite numbers beside e; effect_params_se and the kept effect's se"

# --- the residual plots: before and after, no empty legend entry ------------
legend() { # legend FILE: the legend texts, one per line
    awk '/<g class="legend"/ { on = 1 } on && /<text / { sub(/.*<text[^>]*>/, ""); sub(/<\/text>.*/, ""); print }
         on && /<\/g>/ { on = 0 }' "$1"
}
for f in residual acf spectrum mse_vs_T run1; do
    [ "$(legend "$D/$f.svg" | grep -c '^$')" -eq 0 ] && [ "$(legend "$D/$f.svg" | wc -l)" -gt 0 ]
    result $? "$f.svg: a legend, no entry empty"
done
grep -q '>angle residual, baseline (rad)</text>' "$D/residual.svg" &&
    grep -q '>angle residual, after tracing (rad)</text>' "$D/residual.svg" &&
    [ "$(grep -c '<g class="panel">' "$D/residual.svg")" -eq 3 ] &&
    [ "$(grep -c '<polyline' "$D/residual.svg")" -ge 9 ]
result $? "residual.svg: a panel of the baseline residual and one after tracing (3 runs each), the C_l residual"
for f in acf spectrum; do
    legend "$D/$f.svg" | grep -qx 'baseline residual' &&
        legend "$D/$f.svg" | grep -qx 'after tracing' &&
        [ "$(grep -c '<polyline' "$D/$f.svg")" -ge 2 ]
    result $? "$f.svg: the baseline residual and the residual after tracing"
done

# --- mse_vs_T.svg: y tick labels that read as numbers and fit ---------------
# Each ends at its x (text-anchor end); 7.8 px a character (0.6 em at 13 px)
# bounds its width; the rotated y label ends at x = 30.
awk '/<g class="ticks"/ { on = 1 } on && /text-anchor="end"/ {
         x = $0; sub(/.* x="/, "", x); sub(/".*/, "", x)
         t = $0; sub(/.*">/, "", t); sub(/<\/text>.*/, "", t)
         n++
         if (t !~ /^-?[0-9]+(\.[0-9]+)?(e-?[0-9]+)?$/) bad++
         if (t ~ /e/) { ex = t; sub(/.*e/, "", ex); if (ex % 3 != 0) bad++; eng++ }
         if (length(t) > 9) bad++
         if (x - 7.8 * length(t) < 30) bad++ }
     on && /<\/g>/ { on = 0 }
     END { exit !(n >= 3 && bad == 0) }' "$D/mse_vs_T.svg"
result $? "mse_vs_T.svg: $(grep -c 'text-anchor="end"' "$D/mse_vs_T.svg") y tick labels, each a number in at most 9 characters (engineering notation), clear of the y label"

echo "trace_outputs.sh: $pass/$total tests ok"
[ "$pass" -eq "$total" ]
