#!/bin/sh
# rollsim compare on rig logs with a known answer (rollsim synth, poly5_ic1
# truth, 3 s at 1 kHz). The logs use a 2^30-count encoder so that the
# release angle each run starts from is exact to 6e-9 rad: with the true
# parameter set the residual is then the integrator's alone.
#  - RMS, max and fit % of a wrong set (no friction on friction logs) equal
#    those computed here in awk from `rollsim simulate` on the same log;
#  - the true set, with the effect, leaves microradians where the wrong
#    one leaves centiradians; the same for the two measurement effects
#    (offset and delay, each needed) and for a logged servo torque;
#  - plots and summary.json are written, a diverging set is reported and
#    still exits 0, and bad command lines and inputs give 2 and 1.
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/support/checks.sh"

CPR=1073741824
synth() { # prefix, then synth options
    prefix=$1; shift
    "$ROLLSIM" synth --preset poly5_ic1 --cpr $CPR --out-prefix "$work/$prefix" "$@" >/dev/null
}
compare() { # out dir, params, logs...
    out=$1 params=$2; shift 2
    args=""
    for l in "$@"; do args="$args --log $work/$l"; done
    # shellcheck disable=SC2086
    "$ROLLSIM" compare --params "$work/$params" $args --out "$work/$out" >"$work/$out.stdout" \
        2>"$work/$out.stderr"
}

# poly5_ic1 (docs/model.md, "Presets": Tables 3 and 4 x 1e-5), written out here.
cat >"$work/base.params" <<EOF
structure = vortex
order = 5
T_s = 0.11
e0 = 0.0013e-5
e1 = -832.4707e-5
e2 = 44.9291e-5
e3 = -176.9133e-5
e4 = 53.6139e-5
e5 = -6.8358e-5
e6 = 0.2501e-5
EOF
with() { # name, extra lines
    name=$1; shift
    { cat "$work/base.params"; printf '%s\n' "$@"; } >"$work/$name.params"
}
with coulomb "effect.coulomb_Nm = 0.05" "effect.stiction_band_radps = 0.02"
with meas "effect.encoder_offset_rad = 0.02" "effect.measurement_delay_s = 0.005"
with offset_only "effect.encoder_offset_rad = 0.02"
with delay_only "effect.measurement_delay_s = 0.005"

synth fr --effect coulomb_friction=0.05 --phi0 -1.12,1.02
synth me --effect encoder_offset=0.02 --effect measurement_delay=0.005 --phi0 -0.9
synth pu --u-pulse 0.5@0.5:0.8 --phi0 -0.7

# 1. The figures against an independent computation: simulate the wrong
# set with rollsim simulate (RK4 at compare's step, sampled at the log's times),
# RMS, max and fit % = 100 (1 - |y - yhat| / |y - mean y|) in awk.
if compare wrong base.params fr1.csv fr2.csv; then ok; else bad "compare (wrong set) exit $?"; fi
s="$work/wrong/summary.json"
for r in 1 2; do
    k=$(sed -n 's/.*"rk4_steps_per_sample": *\([0-9]*\).*/\1/p' "$s" | sed -n "${r}p")
    check "run $r: steps per sample reported ($k)" test -n "$k"
    "$ROLLSIM" simulate --params "$work/base.params" --input "$work/fr$r.csv" \
        --dt "$(awk -v k="$k" 'BEGIN { printf "%.17g", 0.001 / k }')" --out "$work/sim$r.csv"
    expect=$(awk -F, -v cpr=$CPR -v k="$k" '
        FNR == 1 { file++ }
        file == 1 && FNR > 1 && (FNR - 2) % k == 0 { sim[n1++] = $2 }
        file == 2 && /^[0-9-]/ { y[n2++] = $2 * 2 * 3.14159265358979323846 / cpr }
        END {
            for (i = 0; i < n2; i++) mean += y[i] / n2
            for (i = 0; i < n2; i++) {
                d = y[i] - sim[i]; sse += d * d; if (d < 0) d = -d; if (d > mx) mx = d
                spread += (y[i] - mean) ^ 2
            }
            printf "%.10g %.10g %.10g %d %d\n", sqrt(sse / n2), mx, 100 * (1 - sqrt(sse) / sqrt(spread)), n1, n2
        }' "$work/sim$r.csv" "$work/fr$r.csv")
    set -- $expect

    check "run $r: $4 simulated rows for $5 log rows" test "$4" -ge "$5"
    check "run $r: rms $(json_num "$s" rms_rad $r) vs $1" within "$(json_num "$s" rms_rad $r)" "$1" 1e-6
    check "run $r: max $(json_num "$s" max_rad $r) vs $2" within "$(json_num "$s" max_rad $r)" "$2" 1e-6
    check "run $r: fit $(json_num "$s" fit_pct $r) vs $3" within "$(json_num "$s" fit_pct $r)" "$3" 1e-8
    check "run $r: the wrong set misses by centiradians" less 0.005 "$(json_num "$s" rms_rad $r)"
    check "run $r: plot written" grep -q "measured - simulated" "$work/wrong/run$r.svg"
done
check "pooled RMS is the samples' RMS" within "$(json_num "$s" rms_rad 3)" \
    "$(awk -v a="$(json_num "$s" rms_rad 1)" -v b="$(json_num "$s" rms_rad 2)" 'BEGIN { printf "%.17g", sqrt((a * a + b * b) / 2) }')" 1e-9
check "stdout table names both logs" grep -q "fr2.csv" "$work/wrong.stdout"

# 2. The true sets: the effect, the measurement effects and the torque used.
compare right coulomb.params fr1.csv fr2.csv
check "friction: true set rms < 2e-5 rad ($(json_num "$work/right/summary.json" rms_rad 3))" \
    less "$(json_num "$work/right/summary.json" rms_rad 3)" 2e-5
check "friction: fit above 99.99 %" less 99.99 "$(json_num "$work/right/summary.json" fit_pct 3)"
compare meas meas.params me1.csv
check "offset + delay: true set rms < 2e-5 rad ($(json_num "$work/meas/summary.json" rms_rad))" \
    less "$(json_num "$work/meas/summary.json" rms_rad)" 2e-5
for part in base offset_only delay_only; do
    compare "$part" "$part.params" me1.csv
    check "offset + delay: $part leaves > 1e-3 rad" less 1e-3 "$(json_num "$work/$part/summary.json" rms_rad)"
done
# 20 ms of delay do not fit the measurement ring at 16 steps per sample
# (the finest the step rule may pick on this encoder): a coarser one is used.
synth dl --effect measurement_delay=0.02 --phi0 -0.9
with delay20 "effect.measurement_delay_s = 0.02"
if compare long_delay delay20.params dl1.csv; then ok; else bad "20 ms delay: exit $?"; fi
check "20 ms delay: true set rms < 2e-5 rad ($(json_num "$work/long_delay/summary.json" rms_rad))" \
    less "$(json_num "$work/long_delay/summary.json" rms_rad)" 2e-5
check "pulse log carries torque" awk -F, '/^[0-9]/ && $3 != 0 { f = 1 } END { exit !f }' "$work/pu1.csv"
compare pulse base.params pu1.csv
check "logged torque: rms < 2e-5 rad ($(json_num "$work/pulse/summary.json" rms_rad))" \
    less "$(json_num "$work/pulse/summary.json" rms_rad)" 2e-5
awk -F, 'BEGIN { OFS = "," } /^[0-9]/ { $3 = 0 } { print }' "$work/pu1.csv" >"$work/nopulse.csv"
compare nopulse base.params nopulse.csv
check "the same log without its torque is missed" less 1e-3 "$(json_num "$work/nopulse/summary.json" rms_rad)"

# A log that starts 0.3 s before its release: warned about, still compared.
awk -F, '/^#/ || /^t_s/ { print; next }
    !held { for (i = 0; i < 300; i++) printf "%.6f,%s,%s\n", i * 0.001, $2, $3; held = 1 }
    { $1 = sprintf("%.6f", $1 + 0.3); print }' OFS=, "$work/fr1.csv" >"$work/held.csv"
if compare held coulomb.params held.csv; then ok; else bad "held log: exit $?"; fi
check "held log: warned that it starts before its release" grep -q "starts before its release" \
    "$work/held.stderr"
check "logs from the release: no such warning" test ! -s "$work/right.stderr"

# 3. A set that diverges is a result: exit 0, null figures, a warning.
with diverge "e1 = 5"
sed -i '/^e1 = -832/d' "$work/diverge.params"
if compare div diverge.params fr1.csv; then ok; else bad "diverging set: exit $?"; fi
check "diverging set: diverged true" grep -q '"diverged": true' "$work/div/summary.json"
check "diverging set: rms null" test "$(json_num "$work/div/summary.json" rms_rad)" = null
check "diverging set: warned" grep -q "diverged" "$work/div.stderr"

# 4. Bad command lines (2) and bad inputs (1), each with its message.
expect_status() { # status, message pattern, args...
    want=$1 pattern=$2; shift 2
    "$ROLLSIM" compare "$@" >/dev/null 2>"$work/err"
    got=$?
    check "compare $*: status $got, want $want" test "$got" -eq "$want"
    check "compare $*: message '$pattern'" grep -q "$pattern" "$work/err"
}
L="$work/fr1.csv"
expect_status 2 "required" --log "$L" --out "$work/x"
expect_status 2 "required" --params "$work/base.params" --out "$work/x"
expect_status 2 "unknown option '--fit'" --params "$work/base.params" --log "$L" --out "$work/x" --fit
expect_status 2 "needs a value" --params "$work/base.params" --log "$L" --out
expect_status 2 "same log" --params "$work/base.params" --log "$L" --log "$work/../$(basename "$work")/fr1.csv" --out "$work/x"
expect_status 1 "missing.csv" --params "$work/base.params" --log "$work/missing.csv" --out "$work/x"
expect_status 1 "nope.params" --params "$work/nope.params" --log "$L" --out "$work/x"
with short_T "T_s = 0.0004" # under two steps at any substep compare tries
sed -i '/^T_s = 0.11$/d' "$work/short_T.params"
expect_status 1 "MODEL_EDELAY_CAPACITY" --params "$work/short_T.params" --log "$L" --out "$work/x"
: >"$work/afile"
expect_status 1 "afile" --params "$work/base.params" --log "$L" --out "$work/afile"
check "nothing written for refused runs" test ! -e "$work/x"
"$ROLLSIM" compare --help | grep -q "usage: rollsim compare" && ok || bad "--help"

echo "compare.sh: $pass/$total tests ok"
