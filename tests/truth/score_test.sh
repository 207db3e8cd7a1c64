#!/bin/sh
# truthscore on hand-written summaries: the new summary.json keys of
# BOARD.md ("effects", "partly_explained", "unexplained_peaks",
# "T_interval_s") and today's ("effect", "effect_params",
# "unexplained_peak_hz"), each way a case can fail.
BUILD=${BUILD:-build/host}
SCORE=$BUILD/truth/truthscore
. "$(dirname "$0")/checks.sh"
field() { printf '%s\n' "$1" | awk -F '\t' -v k="$2" '$1 == "ROW" { print $k }'; }

cat >"$work/two.truth" <<'T'
case=two
excitation=free
T_s=0.1
expect=effects
effects=stick_slip_friction,measurement_delay
accept.stick_slip_friction=stick_slip_friction,coulomb_friction
stick_slip_friction.coulomb_Nm=0.03
accept.measurement_delay=measurement_delay
measurement_delay.measurement_delay_s=0.002
outside=sting_mode
peak_hz=30
T
cat >"$work/new.json" <<'J'
{"effect": "coulomb_friction", "effect_params": {"coulomb_Nm": 0.5},
 "effects": [{"name": "measurement_delay", "params": {"measurement_delay_s": 0.0021}, "se": {}},
             {"name": "coulomb_friction", "params": {"coulomb_Nm": 0.0285}, "se": {}}],
 "partly_explained": true, "unexplained_peaks": [{"hz": 31.5, "share": 0.4}, {"hz": 3.3, "share": 0.1}],
 "unexplained_peak_hz": 31.5, "T_interval_s": [0.095, 0.104], "T_s": 0.098,
 "rms_before_rad": 0.01, "rms_after_rad": 0.004}
J
row=$("$SCORE" "$work/two.truth" "$work/new.json")
check "new keys: both effects named, any order (got $(field "$row" 19))" test "$(field "$row" 18)" = PASS
check "new keys: sizes in truth order" test "$(field "$row" 6)" = "-5.0%/+5.0%"
check "new keys: T interval holds the truth" test "$(field "$row" 10)" = yes
check "new keys: one DETECT line per effect" test "$(printf '%s\n' "$row" | grep -c '^DETECT.*1$')" = 2

sed 's/"partly_explained": true/"partly_explained": false/' "$work/new.json" >"$work/whole.json"
row=$("$SCORE" "$work/two.truth" "$work/whole.json")
check "a library effect with one outside it must be partly explained" \
    sh -c "printf '%s' '$(field "$row" 19)' | grep -q 'not partly_explained'"
sed 's/{"hz": 31.5, "share": 0.4}, {"hz": 3.3/{"hz": 3.3, "share": 0.4}, {"hz": 31.5/' "$work/new.json" >"$work/peak.json"
row=$("$SCORE" "$work/two.truth" "$work/peak.json")
check "the strongest peak is the one scored" test "$(field "$row" 18)" = FAIL
sed 's/"rms_after_rad": 0.004/"rms_after_rad": 0.0061, "noise_floor_rad": 0.006/' "$work/new.json" >"$work/floor.json"
row=$("$SCORE" "$work/two.truth" "$work/floor.json")
check "an outside effect too: lowered is enough" test "$(field "$row" 17)" = 1
sed 's/^outside=.*/outside=none/; /^peak_hz/d' "$work/two.truth" >"$work/lib.truth"
row=$("$SCORE" "$work/lib.truth" "$work/floor.json")
check "library effects alone: x0.61 down to the floor passes" test "$(field "$row" 17)" = 1
sed 's/"noise_floor_rad": 0.006/"noise_floor_rad": 0.005/' "$work/floor.json" >"$work/above.json"
row=$("$SCORE" "$work/lib.truth" "$work/above.json")
check "library effects alone: x0.61, 1.22 floors, fails" test "$(field "$row" 17)$(field "$row" 18)" = 0FAIL
sed 's/"T_s": 0.098/"T_s": 0.115/' "$work/new.json" >"$work/T.json"
row=$("$SCORE" "$work/two.truth" "$work/T.json")
check "T 15 ms off fails" test "$(field "$row" 16)$(field "$row" 18)" = 0FAIL

cat >"$work/none.truth" <<'T'
case=none
excitation=chirp
T_s=0.09
expect=none
effects=none
outside=none
T
cat >"$work/old.json" <<'J'
{"effect": "gravity_imbalance", "effect_params": {"imbalance_Nm": 5.7, "imbalance_phase_rad": 0.1},
 "unexplained_peak_hz": null, "T_s": 0.091, "rms_before_rad": 0.0003, "rms_after_rad": 0.0002}
J
row=$("$SCORE" "$work/none.truth" "$work/old.json")
check "old keys: a named effect on no-effect data is a false discovery" test "$(field "$row" 14)$(field "$row" 18)" = 1FAIL
sed 's/"effect": "gravity_imbalance"/"effect": "none"/' "$work/old.json" >"$work/oldnone.json"
row=$("$SCORE" "$work/none.truth" "$work/oldnone.json")
check "old keys: none on no-effect data passes" test "$(field "$row" 18)" = PASS
row=$("$SCORE" "$work/none.truth" --failed "rollsim trace exit 1: x")
check "a failed trace fails" test "$(field "$row" 18)" = FAIL
"$SCORE" "$work/none.truth" /nonexistent.json >/dev/null 2>&1
check "unreadable summary: exit 1" test $? -eq 1
printf '{"effect": ' >"$work/bad.json"
"$SCORE" "$work/none.truth" "$work/bad.json" >/dev/null 2>"$work/err"
check "broken JSON: exit 1 with the byte" sh -c "[ $? -eq 1 ] && grep -q 'not JSON at byte' '$work/err'"
"$SCORE" >/dev/null 2>&1
check "no arguments: exit 2" test $? -eq 2
echo "truthscore: $pass/$total tests ok"
