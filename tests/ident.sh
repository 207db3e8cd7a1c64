#!/bin/sh
# The identification loop end to end on synthetic rig logs (rollsim synth):
# identify recovers T on logs with no added effect; trace names each
# candidate effect of the library, recovers its size within the tolerance
# stated below, and halves the held-out RMS error; a log with no added
# effect gives "none"; a periodic disturbance torque (in no model) gives
# "unexplained" with its frequency. Each case: two 3 s fit releases, one
# held-out release, 1 kHz, 16384 counts per revolution, no other noise.
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/support/checks.sh"

synth() { # name, effect options...
    name=$1; shift
    "$ROLLSIM" synth --preset poly5_ic1 --phi0 -1.12,1.02,-0.7 --out-prefix "$work/$name" "$@" \
        >/dev/null
}

trace() { # name [extra trace options]
    name=$1; shift
    "$ROLLSIM" trace --log "$work/${name}1.csv" --log "$work/${name}2.csv" \
        --holdout "$work/${name}3.csv" --out "$work/$name" "$@" >/dev/null
}

# Case: name, effect expected, summary key, true size, relative tolerance, synth options.
effect_case() {
    name=$1 want=$2 key=$3 size=$4 tol=$5; shift 5
    if ! synth "$name" "$@" || ! trace "$name"; then
        bad "$name: synth or trace failed"
        return
    fi
    s="$work/$name/summary.json"
    got=$(json_str "$s" effect)
    check "$name: effect is $want (got $got)" test "$got" = "$want"
    v=$(json_num "$s" "$key")
    check "$name: $key = $v within $tol of $size" within "$v" "$size" "$tol"
    before=$(json_num "$s" rms_before_rad)
    after=$(json_num "$s" rms_after_rad)
    half=$(awk -v b="$before" 'BEGIN { print b / 2 }')
    check "$name: held-out RMS $before -> $after, not below half" less "$after" "$half"
    check "$name: fit RMS falls" less "$(json_num "$s" fit_rms_after_rad)" \
        "$(json_num "$s" fit_rms_before_rad)"
    for f in report.md run1.svg run3.svg residual.svg acf.svg spectrum.svg mse_vs_T.svg \
        params_after.txt; do
        check "$name: $f written" test -s "$work/$name/$f"
    done
}

# No added effect: identify recovers T (0.11 s) within 0.01 s; trace says none.
if synth base; then
    "$ROLLSIM" identify --log "$work/base1.csv" --log "$work/base2.csv" --out "$work/base.params" \
        >"$work/identify.md"
    T=$(sed -n 's/^T_s = //p' "$work/base.params")
    check "identify: T = $T within 0.01 s of 0.11" awk -v t="$T" 'BEGIN { exit !(t != "" && t >= 0.10 && t <= 0.12) }'
    check "identify: report gives the condition number" grep -q "condition number" "$work/identify.md"
    if trace base; then
        got=$(json_str "$work/base/summary.json" effect)
        check "base: no false discovery (effect $got)" test "$got" = none
        check "base: no peak reported" test "$(json_num "$work/base/summary.json" unexplained_peak_hz)" = null
    else
        bad "base: trace failed"
    fi
else
    bad "base: synth failed"
fi

# A servo torque pulse, logged: eq. (40) and the simulation take it in, so
# the fit stays at the floor (one candidate keeps this case short).
if synth pulse --u-pulse 0.5@1.0:1.5 && trace pulse --candidates encoder_offset; then
    got=$(json_str "$work/pulse/summary.json" effect)
    check "pulse: the logged servo torque is modelled (effect $got)" test "$got" = none
else
    bad "pulse: synth or trace failed"
fi

# Tolerances: 10 % on torque sizes, 5 % on the measurement effects.
effect_case coulomb coulomb_friction coulomb_Nm 0.05 0.10 --effect coulomb_friction=0.05
effect_case quad quadratic_damping quad_damping_Nms2 0.002 0.10 --effect quadratic_damping=0.002
# At one tunnel speed the odd part of the imbalance torque (A sin phi) is
# nearly the aerodynamic stiffness e1 phi; the even part is what the data
# can separate, so the case puts the centre of mass there (phase pi/2).
effect_case imbalance gravity_imbalance imbalance_Nm 0.2 0.10 \
    --effect gravity_imbalance=0.2,phase=1.5707963
effect_case offset encoder_offset encoder_offset_rad 0.02 0.05 --effect encoder_offset=0.02
effect_case delay measurement_delay measurement_delay_s 0.005 0.05 --effect measurement_delay=0.005
# Under a logged servo torque pulse (the board's own excitations, chirp and
# PRBS too, are in the truth suite and tests/trace_rates.sh).
effect_case pulse_quad quadratic_damping quad_damping_Nms2 0.002 0.10 \
    --effect quadratic_damping=0.002 --u-pulse 0.5@1.0:1.5

# Out of the library: a 7 Hz disturbance torque of 0.2 N m.
if synth dist --disturbance 0.2@7 && trace dist; then
    s="$work/dist/summary.json"
    got=$(json_str "$s" effect)
    check "dist: effect is unexplained (got $got)" test "$got" = unexplained
    hz=$(json_num "$s" unexplained_peak_hz)
    check "dist: peak $hz Hz within 0.3 Hz of 7" awk -v f="$hz" 'BEGIN { exit !(f != "null" && f >= 6.7 && f <= 7.3) }'
    check "dist: no effect listed" grep -q '"effects": \[\]' "$s"
else
    bad "dist: synth or trace failed"
fi

# Two effects at once: both named, in the order kept, refitted together.
if synth two --effect coulomb_friction=0.05 --effect measurement_delay=0.003 && trace two; then
    s="$work/two/summary.json"
    names=$(sed -n '/"effects"/,/\]/p' "$s" | sed -n 's/.*"name": "\([a-z_]*\)".*/\1/p' | sort | tr '\n' ' ')
    check "two: effects are coulomb_friction and measurement_delay (got $names)" \
        test "$names" = "coulomb_friction measurement_delay "
    tc=$(sed -n '/"effects"/,/\]/p' "$s" | sed -n 's/.*"params": {[^}]*"coulomb_Nm": \([-+0-9.e]*\).*/\1/p' | head -n 1)
    tau=$(sed -n '/"effects"/,/\]/p' "$s" | sed -n 's/.*"params": {[^}]*"measurement_delay_s": \([-+0-9.e]*\).*/\1/p' | head -n 1)
    check "two: T_c = $tc within 10 % of 0.05" within "$tc" 0.05 0.10
    check "two: tau = $tau within 10 % of 0.003" within "$tau" 0.003 0.10
    check "two: not partly explained" grep -q '"partly_explained": false' "$s"
    before=$(json_num "$s" rms_before_rad)
    check "two: held-out RMS $before -> $(json_num "$s" rms_after_rad), below a tenth" less \
        "$(json_num "$s" rms_after_rad)" "$(awk -v b="$before" 'BEGIN { print b / 10 }')"
else
    bad "two: synth or trace failed"
fi

# A library effect with a disturbance no model has: the effect is kept, the
# result is partly explained, and the unexplained peak is the disturbance's
# 7 Hz, not the roll oscillation (about 3.5 Hz).
if synth part --effect coulomb_friction=0.05 --disturbance 0.2@7 && trace part; then
    s="$work/part/summary.json"
    got=$(json_str "$s" effect)
    check "part: effect is coulomb_friction (got $got)" test "$got" = coulomb_friction
    check "part: partly explained" grep -q '"partly_explained": true' "$s"
    hz=$(json_num "$s" unexplained_peak_hz)
    check "part: first unexplained peak $hz Hz within 0.3 Hz of 7" awk -v f="$hz" 'BEGIN { exit !(f != "null" && f >= 6.7 && f <= 7.3) }'
    share=$(sed -n 's/.*"unexplained_peaks": \[{"hz": [-+0-9.e]*, "share": \([-+0-9.e]*\)}.*/\1/p' "$s")
    check "part: the 7 Hz peak holds $share of the residual energy, over half" less 0.5 "$share"
else
    bad "part: synth or trace failed"
fi

# Bad input: a clear error and no output.
printf '# rollrig-log 1\nt_s,phi_rad\n0,0.1\n0.001,nan\n' >"$work/bad.csv"
if "$ROLLSIM" identify --log "$work/bad.csv" --out "$work/bad.params" 2>"$work/err.txt"; then
    bad "identify accepted a log with a NaN"
else
    check "identify: error names the file and line" grep -q "bad.csv:4" "$work/err.txt"
    check "identify: nothing written" test ! -e "$work/bad.params"
fi
check "trace: --holdout is required" sh -c "! '$ROLLSIM' trace --log '$work/base1.csv' --out '$work/x' 2>/dev/null"
check "synth: unknown effect rejected" sh -c "! '$ROLLSIM' synth --preset poly5_ic1 --phi0 0.5 --effect spin=1 --out-prefix '$work/y' 2>/dev/null"

# synth --effect stick_slip_friction=T_C,breakaway=T_B: from -0.3 rad
# (T_C 0.1, T_B 0.4 N m) the wing sticks at 0.7856 s at 0.028689 rad = 74.8
# counts (tests/support/reference_model.c at 1 us, as tests/test_stick_slip.c)
# and stays; with Coulomb friction alone it is still moving then.
stick_synth() { # prefix, effect
    "$ROLLSIM" synth --preset poly5_ic1 --phi0 -0.3 --duration 1.5 --effect "$2" \
        --out-prefix "$work/$1" >/dev/null 2>"$work/$1.err"
}
counts_after() { # log, t: "MIN MAX" of the counts from t on
    awk -F, -v lo="$2" '/^[0-9]/ && $1 + 0 >= lo { if (n++ == 0 || $2 < min) min = $2; if ($2 > max) max = $2 }
        END { print min, max }' "$1"
}
if stick_synth stick stick_slip_friction=0.1,breakaway=0.4; then
    set -- $(counts_after "$work/stick1.csv" 0.787)
    check "stick-slip: stuck from 0.787 s on (counts $1 .. $2)" test "$1" = "$2"
    check "stick-slip: stuck at 75 +- 1 counts (got $1)" test "$1" -ge 74 -a "$1" -le 76
    set -- $(counts_after "$work/stick1.csv" 0.775)
    check "stick-slip: still moving at 0.775 s" test "$1" != "$2"
else
    bad "synth stick_slip_friction failed: $(cat "$work/stick.err")"
fi
if stick_synth slip coulomb_friction=0.1,band=0; then
    set -- $(counts_after "$work/slip1.csv" 0.787)
    check "Coulomb friction alone: still moving after 0.787 s" test "$1" != "$2"
else
    bad "synth coulomb_friction failed"
fi
refused() { # description, effect, expected message part
    if stick_synth refused "$2"; then
        bad "$1: accepted"
    else
        rc=$?
        check "$1: exit 2 (got $rc)" test "$rc" -eq 2
        check "$1: says why" grep -q "$3" "$work/refused.err"
    fi
}
refused "synth: breakaway missing" stick_slip_friction=0.1 "needs breakaway="
refused "synth: breakaway below T_C" stick_slip_friction=0.1,breakaway=0.05 "MODEL_EEFFECT"
refused "synth: breakaway on coulomb_friction" coulomb_friction=0.1,breakaway=0.4 \
    "takes no key 'breakaway'"

echo "ident.sh: $pass/$total tests ok"
[ "$pass" -eq "$total" ]
