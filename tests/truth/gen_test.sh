#!/bin/sh
# truthgen's command line: the logs it writes are rig logs rollsim reads
# (MODEL.md "Rig log format"), the truth file says what went in, the same
# seed gives the same bytes, and bad usage is refused with exit 2.
BUILD=${BUILD:-build/host}
GEN=$BUILD/truth/truthgen
. "$(dirname "$0")/checks.sh"
gen() { "$GEN" --preset poly5_ic1 --seed 7 --duration 1 --out "$work" "$@"; }

gen --case a --excite prbs --effect delay:0.003 --effect sting:30:0.001
check "a case: exit 0" test $? -eq 0
check "a case: three logs and a truth file" test -s "$work/a1.csv" -a -s "$work/a3.csv" -a -s "$work/a.truth"
check "a log: rig log header" test "$(head -n 1 "$work/a1.csv")" = "# rollrig-log 1"
check "a log: 16384 counts per revolution" grep -qx '# encoder_cpr=16384' "$work/a1.csv"
check "a log: 1 s at 1 kHz" test "$(grep -c '^[0-9]' "$work/a2.csv")" -eq 1001
check "a log: the servo torque logged" awk -F, '/^[0-9]/ && $3 != 0 { found = 1 } END { exit !found }' "$work/a1.csv"
check "truth: T in 0.08 .. 0.12 s" awk -F= '$1 == "T_s" { ok = $2 >= 0.08 && $2 <= 0.12 } END { exit !ok }' "$work/a.truth"
check "truth: the library effect and its value" grep -qx 'measurement_delay.measurement_delay_s=0.003' "$work/a.truth"
check "truth: the outside effect and its peak" grep -q '^peak_hz=' "$work/a.truth"
check "truth: expects the library effect" grep -qx 'expect=effects' "$work/a.truth"
mkdir "$work/again"
"$GEN" --preset poly5_ic1 --seed 7 --duration 1 --out "$work/again" --case a --excite prbs \
    --effect delay:0.003 --effect sting:30:0.001
check "same seed, same logs" cmp -s "$work/a1.csv" "$work/again/a1.csv"
if [ -x "$BUILD/rollsim" ]; then
    "$BUILD/rollsim" identify --log "$work/a1.csv" --log "$work/a2.csv" --out "$work/a.params" >/dev/null 2>&1
    check "rollsim identify reads the logs" test -s "$work/a.params"
fi
for bad in "--effect nonsense:1" "--effect quad:-1" "--effect detent:0.1:1" "--effect stick_slip:0.05:0.01" \
    "--effect motor_lag:0.01" "--excite sine" "--preset no_such" "--seed 12x"; do
    # shellcheck disable=SC2086
    "$GEN" --case b --preset poly5_ic1 --seed 1 --excite free --out "$work" $bad >/dev/null 2>"$work/err"
    check "refused with exit 2: $bad" test $? -eq 2 -a -s "$work/err"
done
"$GEN" --case b --preset poly5_ic1 --excite free --out "$work" >/dev/null 2>&1
check "no seed: exit 2" test $? -eq 2
echo "truthgen: $pass/$total tests ok"
