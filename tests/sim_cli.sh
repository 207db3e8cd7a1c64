#!/bin/sh
# rollsim simulate and demo from the command line: outputs, sample-and-hold
# torque input against an independent equilibrium computation, and every
# error path (non-zero exit, a message naming file and line, no output).
# Uses $BUILD/rollsim (BUILD=build/host or build/asan).
BUILD=${BUILD:-build/host}
ROLLSIM="$BUILD/rollsim"
DATA=tests/data
T=$(mktemp -d /tmp/sim_cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
passed=0
total=0

ok() { passed=$((passed + 1)); total=$((total + 1)); }
bad() { total=$((total + 1)); echo "sim_cli.sh: FAIL: $*" >&2; }

# expect_fail NAME MESSAGE-FRAGMENT rollsim-args...: non-zero exit, the
# fragment on stderr, and no $T/out.csv left behind.
expect_fail() {
    name=$1; want=$2; shift 2
    rm -f "$T/out.csv"
    if "$ROLLSIM" "$@" >"$T/stdout" 2>"$T/stderr"; then
        bad "$name: exit status 0"
    elif ! grep -qF -- "$want" "$T/stderr"; then
        bad "$name: stderr lacks '$want': $(cat "$T/stderr")"
    elif [ -e "$T/out.csv" ]; then
        bad "$name: left $T/out.csv"
    else
        ok
    fi
}

# phi at time T (s) from a simulate CSV
phi_at() { awk -F, -v t="$2" 'NR > 1 && $1 + 0 >= t - 1e-9 { print $2; exit }' "$1"; }
# |a - b| <= tol
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= tol) }'; }

# --- outputs ---------------------------------------------------------------
"$ROLLSIM" simulate --preset poly5_ic1 --phi0 -1.12 --t-end 3 --dt 0.0002 --integrator euler \
    --out "$T/euler.csv" --svg "$T/euler.svg" 2>"$T/stderr" && ok || bad "euler run: $(cat "$T/stderr")"
[ "$(head -n 1 "$T/euler.csv")" = "t_s,phi_rad,phidot_radps,x1,x2,xvb_r,xvb_l,cl" ] && ok ||
    bad "CSV header: $(head -n 1 "$T/euler.csv")"
[ "$(wc -l <"$T/euler.csv")" -eq 15002 ] && ok || bad "euler rows: $(wc -l <"$T/euler.csv")"
[ "$(sed -n 2p "$T/euler.csv" | cut -d, -f1,2)" = "0,-1.12" ] && ok || bad "first row"
# MODEL.md checkpoints of forward Euler at 0.2 ms (t = 0.1, 1.0, 2.0, 3.0 s)
fails=0
for pair in 0.1:0.7336 1.0:0.1714 2.0:-0.0053 3.0:-0.0045; do
    near "$(phi_at "$T/euler.csv" "${pair%:*}")" "${pair#*:}" 2e-3 || fails=$((fails + 1))
done
[ "$fails" -eq 0 ] && ok || bad "$fails MODEL.md checkpoints off by more than 2e-3 rad"
grep -q '</svg>' "$T/euler.svg" && grep -q 'roll angle' "$T/euler.svg" && ok || bad "SVG"

# defaults: RK4 at 1 ms for 3 s, CSV on standard output
"$ROLLSIM" simulate --preset linear_ic1 --phi0 -1.12 >"$T/stdout.csv" 2>"$T/stderr" && ok ||
    bad "default run"
[ "$(wc -l <"$T/stdout.csv")" -eq 3002 ] && ok || bad "default rows: $(wc -l <"$T/stdout.csv")"
"$ROLLSIM" simulate --help | grep -q "default 0.001 s for rk4" && ok || bad "--help dt default"

# a parameter file with the preset's numbers gives the preset's trajectory
"$ROLLSIM" simulate --preset poly5_ic2 --phi0 -0.89 --out "$T/preset.csv" &&
"$ROLLSIM" simulate --params "$DATA/poly5_ic2.params" --phi0 -0.89 --out "$T/params.csv" &&
cmp -s "$T/preset.csv" "$T/params.csv" && ok || bad "params file differs from preset"

# measurement effects: phi_rad is what the encoder reports, phi(t - tau) +
# delta; the other columns are the state and do not change
sed 's/^T_s = .*/&\neffect.encoder_offset_rad = 0.01\neffect.measurement_delay_s = 0.002/' \
    "$DATA/poly5_ic2.params" >"$T/measured.params"
"$ROLLSIM" simulate --params "$T/measured.params" --phi0 -0.89 --out "$T/measured.csv" &&
    ok || bad "measurement effects run"
# row k of measured = row k - 2 of the state (tau = 2 steps of 1 ms) + 0.01
worst=$(awk -F, 'NR == FNR { phi[FNR] = $2; x1[FNR] = $4; next }
    FNR > 3 { d = $2 - (phi[FNR - 2] + 0.01); if (d < 0) d = -d; if (d > w) w = d;
              if ($4 != x1[FNR]) w = 1 }
    END { print w + 0 }' "$T/params.csv" "$T/measured.csv")
near "$worst" 0 1e-6 && ok || bad "measured angle off by $worst from phi(t - 2 ms) + 0.01"

# --- torque input ----------------------------------------------------------
# A constant servo torque u moves the rest point to Q C_l(phi) + u / I_w = 0.
# The expectation is computed here from MODEL.md's formulas (awk, double),
# not by the model: linear_ic1 at rest has X_vb = X_s.
u=1.0
awk -v u=$u 'BEGIN {
    print "# rollrig-log 1"; print "# sample_hz=500"; print "t_s,phi_rad,u_Nm"
    for (i = 0; i <= 2000; i++) printf "%.3f,0.0,%g\n", i / 500, u }' >"$T/torque.csv"
expected=$(awk -v u=$u '
function atan(x) { return atan2(x, 1) }
function xs(alpha, lam,   A, B, Gc, G, C0, D) {
    A = 1.1 * sin(alpha) * sin(lam); B = 4 * A
    Gc = 0.8 * cos(4 * (lam - 20 / 57.3)); G = 5.11 * (lam + 2.65 / 57.3) * (alpha - 3.5 / 57.3)
    C0 = G - B + A; D = B * B + 4 * A * (C0 - Gc)
    return D >= 0 ? (B - sqrt(D)) / (2 * A) : (B + sqrt(-D)) / (2 * A)
}
function f(phi,   ts, alpha, d, cl) {
    ts = sin(0.523 - 0.090) / cos(0.523 - 0.090)
    alpha = atan(cos(phi) * ts); d = atan(ts * sin(phi))
    cl = -0.0011e-5 - 874.6448e-5 * phi - 94.7339e-5 * (xs(alpha, 0.436 - d) - xs(alpha, 0.436 + d))
    return 0.5 * 1.2 * 91 * 91 * 0.18 * 0.933 / 0.0305 * cl + u / 0.0305
}
BEGIN { lo = -0.5; hi = 0.5; for (k = 0; k < 80; k++) { m = (lo + hi) / 2; if (f(m) > 0) lo = m; else hi = m } print (lo + hi) / 2 }')
"$ROLLSIM" simulate --preset linear_ic1 --phi0 0 --t-end 4 --input "$T/torque.csv" \
    --out "$T/torque_run.csv" 2>"$T/stderr" && ok || bad "torque run: $(cat "$T/stderr")"
reached=$(awk -F, 'NR > 1 && $1 >= 3.5 { s += $2; n++ } END { print s / n }' "$T/torque_run.csv")
[ -n "$SIM_CLI_VERBOSE" ] && echo "torque: reached $reached expected $expected" >&2
near "$reached" "$expected" 5e-4 && ok || bad "torque equilibrium $reached, expected $expected"
awk -v e="$expected" 'BEGIN { exit !(e > 0.05) }' && ok || bad "expected shift $expected too small"
# a log of zero torque changes nothing
sed 's/,1$/,0/' "$T/torque.csv" >"$T/zero.csv"
"$ROLLSIM" simulate --preset linear_ic1 --phi0 0.3 --t-end 2 --input "$T/zero.csv" --out "$T/a.csv" &&
"$ROLLSIM" simulate --preset linear_ic1 --phi0 0.3 --t-end 2 --out "$T/b.csv" &&
cmp -s "$T/a.csv" "$T/b.csv" && ok || bad "zero-torque log changes the run"
# --phi0 defaults to the log's first angle, --t-end to its span
printf '# rollrig-log 1\nt_s,phi_rad,u_Nm\n0,-0.5,0\n0.01,-0.49,0\n0.02,-0.48,0\n' >"$T/short.csv"
"$ROLLSIM" simulate --preset poly5_ic1 --input "$T/short.csv" --out "$T/s.csv" &&
[ "$(sed -n 2p "$T/s.csv" | cut -d, -f2)" = "-0.5" ] && [ "$(wc -l <"$T/s.csv")" -eq 22 ] && ok ||
    bad "defaults from the log"

# --- errors ----------------------------------------------------------------
# all or nothing: a plot that cannot be written leaves no CSV either
expect_fail "unwritable SVG" "cannot create" simulate --preset poly5_ic1 --phi0 -1 \
    --out "$T/out.csv" --svg "$T/no-such-dir/x.svg"
expect_fail "no command" "usage: rollsim"
expect_fail "unknown option" "unknown option '--phi'" simulate --preset poly5_ic1 --phi 1
expect_fail "two sources" "one of --preset NAME or --params FILE" simulate --preset poly5_ic1 \
    --params x --phi0 0
expect_fail "no source" "one of --preset NAME or --params FILE" simulate --phi0 0
expect_fail "unknown preset" "unknown preset 'poly6'" simulate --preset poly6 --phi0 0
expect_fail "no phi0" "--phi0 RAD is required" simulate --preset poly5_ic1
expect_fail "bad phi0" "--phi0 'abc' is not a decimal number" simulate --preset poly5_ic1 --phi0 abc
expect_fail "nan dt" "--dt 'nan' is not a decimal number" simulate --preset poly5_ic1 --phi0 0 --dt nan
expect_fail "bad integrator" "'rk2' is neither rk4 nor euler" simulate --preset poly5_ic1 \
    --phi0 0 --integrator rk2
expect_fail "T under two steps" "MODEL_EDELAY_CAPACITY" simulate --preset poly5_ic1 --phi0 0 \
    --dt 0.07 --out "$T/out.csv"
expect_fail "negative t-end" "t-end '-1' must be a positive" simulate --preset poly5_ic1 --phi0 0 \
    --t-end -1 --out "$T/out.csv"
expect_fail "params line" "$DATA/bad_key.params:4: unknown key 'speed'" simulate \
    --params "$DATA/bad_key.params" --phi0 0 --out "$T/out.csv"
expect_fail "params missing" "nonexistent.params: cannot open" simulate \
    --params "$T/nonexistent.params" --phi0 0 --out "$T/out.csv"
expect_fail "params rejected" "MODEL_ERIG" simulate --params "$DATA/negative_inertia.params" \
    --phi0 0 --out "$T/out.csv"
expect_fail "log line" "$DATA/bad_number.csv:6: u_Nm: 'x' is not a decimal number" simulate \
    --preset poly5_ic1 --phi0 0 --input "$DATA/bad_number.csv" --out "$T/out.csv"
expect_fail "log irregular" "$DATA/dropped_sample.csv:8: irregular time" simulate \
    --preset poly5_ic1 --phi0 0 --input "$DATA/dropped_sample.csv" --out "$T/out.csv"
awk 'BEGIN { print "# rollrig-log 1"; print "t_s,phi_rad,u_Nm"
             for (i = 0; i <= 900; i++) printf "%.6f,0,0\n", i / 300 }' >"$T/300hz.csv"
expect_fail "log rate" "not a whole multiple of dt = 0.001 s" simulate --preset poly5_ic1 \
    --phi0 0 --input "$T/300hz.csv" --out "$T/out.csv"
expect_fail "log too short" "less than t-end = 3 s" simulate --preset poly5_ic1 --phi0 0 \
    --input "$T/short.csv" --t-end 3 --out "$T/out.csv"
expect_fail "diverges" "became non-finite at t =" simulate --params "$DATA/diverging.params" \
    --phi0 1 --out "$T/out.csv"

# leaving the envelope warns, counts, and still succeeds
"$ROLLSIM" simulate --params "$DATA/tight_envelope.params" --phi0 -1.12 --out "$T/env.csv" \
    2>"$T/stderr" && grep -q "warning: X_vb outside the parameter set's envelope on [0-9]* of 3001 rows" \
    "$T/stderr" && ok || bad "envelope warning: $(cat "$T/stderr")"

# --- demo ------------------------------------------------------------------
"$ROLLSIM" demo --out "$T/demo/nested" >/dev/null 2>"$T/stderr" && ok || bad "demo: $(cat "$T/stderr")"
[ -f "$T/demo/nested/report.md" ] && grep -q "MODEL.md deviation 4" "$T/demo/nested/report.md" &&
    grep -q "^| IC 4 | poly5_ic2 | -0.69 | -0.36 |" "$T/demo/nested/report.md" && ok || bad "report.md"
[ "$(ls "$T/demo/nested"/*.csv | wc -l)" -eq 6 ] && [ "$(ls "$T/demo/nested"/*.svg | wc -l)" -eq 7 ] &&
    ok || bad "demo files: $(ls "$T/demo/nested")"
[ -z "$(ls "$T/demo/nested" | grep tmp)" ] && ok || bad "demo left temporary files"
expect_fail "demo without --out" "usage: rollsim demo" demo

echo "sim_cli: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
