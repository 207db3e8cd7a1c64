#!/bin/sh
# rollsim synth --effect stick_slip_friction=T_C,breakaway=T_B: from -0.3 rad
# (poly5_ic1, T_C 0.1, T_B 0.4 N m) the wing sticks at 0.7856 s at
# 0.028689 rad = 74.8 counts (tests/support/reference_model.c at 1 us, as
# tests/test_stick_slip.c) and stays; with Coulomb friction alone it is
# still moving then. Bad specifications are refused with exit 2.
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
total=0
ok() { pass=$((pass + 1)); total=$((total + 1)); }
bad() { total=$((total + 1)); echo "FAIL: $*"; }
check() { # description, then a shell condition
    desc=$1; shift
    if "$@"; then ok; else bad "$desc"; fi
}
synth() { # prefix, effect
    "$ROLLSIM" synth --preset poly5_ic1 --phi0 -0.3 --duration 1.5 --effect "$2" \
        --out-prefix "$work/$1" >/dev/null 2>"$work/$1.err"
}
# counts from t_lo on: "MIN MAX"
counts_after() {
    awk -F, -v lo="$2" '/^[0-9]/ && $1 + 0 >= lo { if (n++ == 0 || $2 < min) min = $2; if ($2 > max) max = $2 }
        END { print min, max }' "$1"
}

if synth stick stick_slip_friction=0.1,breakaway=0.4; then
    set -- $(counts_after "$work/stick1.csv" 0.787)
    check "stuck from 0.787 s on (counts $1 .. $2)" test "$1" = "$2"
    check "stuck at 75 +- 1 counts (got $1)" test "$1" -ge 74 -a "$1" -le 76
    set -- $(counts_after "$work/stick1.csv" 0.775)
    check "still moving at 0.775 s" test "$1" != "$2"
else
    bad "synth stick_slip_friction failed: $(cat "$work/stick.err")"
fi
if synth slip coulomb_friction=0.1,band=0; then
    set -- $(counts_after "$work/slip1.csv" 0.787)
    check "Coulomb friction alone: still moving after 0.787 s" test "$1" != "$2"
else
    bad "synth coulomb_friction failed"
fi
refused() { # description, effect, expected message part
    if synth refused "$2"; then
        bad "$1: accepted"
    else
        rc=$?
        check "$1: exit 2 (got $rc)" test "$rc" -eq 2
        check "$1: says why" grep -q "$3" "$work/refused.err"
    fi
}
refused "breakaway missing" stick_slip_friction=0.1 "needs breakaway="
refused "breakaway below T_C" stick_slip_friction=0.1,breakaway=0.05 "model error -10"
refused "breakaway on coulomb_friction" coulomb_friction=0.1,breakaway=0.4 "takes no key 'breakaway'"

echo "synth_stick_slip.sh: $pass/$total tests ok"
[ "$pass" -eq "$total" ]
