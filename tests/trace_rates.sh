#!/bin/sh
# The selection rule of rollsim trace measured on the independent truth
# generator (tests/truth/truthgen, no code shared with the model or the
# candidates): its false-discovery rate on no-effect data sets (seeds,
# release angles, coefficient perturbations and T all drawn by truthgen;
# free releases and the board's servo excitations) and its detection rate
# against effect size, one library effect at a time (docs/trace.md quotes
# the output).
#
#   tests/trace_rates.sh            both tables (make trace-rates)
#   tests/trace_rates.sh --fdr N    only the false-discovery sets, N of them
#
# BUILD (build/host) holds rollsim and truth/truthgen; KEEP=DIR keeps the
# logs and the trace outputs. Each case: two 3 s fit runs, one held-out run.
BUILD=${BUILD:-build/host}
ROLLSIM=${ROLLSIM:-$BUILD/rollsim}
GEN=${GEN:-$BUILD/truth/truthgen}
work=${KEEP:-$(mktemp -d)}
[ -n "$KEEP" ] || trap 'rm -rf "$work"' EXIT
mkdir -p "$work"
n_fdr=20
only_fdr=0
if [ "$1" = --fdr ]; then
    only_fdr=1
    n_fdr=${2:-20}
fi

# One case: name, preset, seed, excitation, effects... Prints the effects
# trace kept (space separated, "-" for none) and "partly" when so.
one() {
    name=$1 preset=$2 seed=$3 excite=$4
    shift 4
    opts=
    for e in "$@"; do
        opts="$opts --effect $e"
    done
    dir=$work/$name
    mkdir -p "$dir"
    # shellcheck disable=SC2086
    if ! "$GEN" --case "$name" --preset "$preset" --seed "$seed" --excite "$excite" \
        --out "$dir" $opts >/dev/null 2>"$dir/gen.err" ||
        ! "$ROLLSIM" trace --log "$dir/${name}1.csv" --log "$dir/${name}2.csv" \
            --holdout "$dir/${name}3.csv" --out "$dir/trace" >/dev/null 2>"$dir/trace.err"; then
        echo FAIL
        return
    fi
    s=$dir/trace/summary.json
    kept=$(sed -n '/"effects"/,/\]/p' "$s" | sed -n 's/.*"name": "\([a-z_]*\)".*/\1/p' | tr '\n' ' ')
    grep -q '"partly_explained": true' "$s" && kept="$kept(partly)"
    echo "${kept:--}"
}

# False discoveries: every fourth set under each servo excitation.
false_sets=0
false_named=0
i=0
while [ "$i" -lt "$n_fdr" ]; do
    case $((i % 4)) in
    0) ex=chirp ;;
    1) ex=prbs ;;
    2) ex=pulses ;;
    *) ex=free ;;
    esac
    [ $((i % 8)) -lt 4 ] && preset=poly5_ic1 || preset=poly5_ic2
    [ $((i % 12)) -eq 11 ] && preset=linear_ic1
    got=$(one "fdr$i" "$preset" $((5000 + i)) "$ex")
    false_sets=$((false_sets + 1))
    [ "$got" = - ] || false_named=$((false_named + 1))
    printf 'no effect  %-8s %-10s seed %d: %s\n' "$ex" "$preset" $((5000 + i)) "$got"
    i=$((i + 1))
done
echo "false-discovery rate: $false_named of $false_sets no-effect sets named an effect"
[ "$only_fdr" -eq 1 ] && exit 0

# Detection against size: two seeds per size (a free release, a chirp), the
# effect counted found when trace keeps it or one the truth file accepts for
# it (accept.NAME=A,B: a truth Coulomb bearing sticks, so stick-slip counts).
echo
echo "| effect | size | found (of 2) |"
echo "|---|---|---|"
for spec in coulomb_friction:coulomb:0.002,0.005,0.01,0.02 \
    quadratic_damping:quad:0.0001,0.0003,0.001,0.003 \
    gravity_imbalance:imbalance:0.01,0.03,0.1,0.3 \
    encoder_offset:offset:0.0005,0.001,0.003,0.01 \
    measurement_delay:delay:0.0003,0.001,0.002,0.005; do
    want=${spec%%:*}
    rest=${spec#*:}
    gen=${rest%%:*}
    for size in $(echo "${rest#*:}" | tr ',' ' '); do
        found=0
        for k in 0 1; do
            case $k in 0) ex=free ;; *) ex=chirp ;; esac
            name=det_${gen}_${size}_$k
            got=$(one "$name" poly5_ic$((k % 2 + 1)) $((7000 + k)) "$ex" "$gen:$size")
            accept=$(sed -n "s/^accept\.$want=//p" "$work/$name/$name.truth" | tr ',' ' ')
            for a in ${accept:-$want}; do
                case " $got " in *" $a "*) found=$((found + 1)); break ;; esac
            done
        done
        echo "| $want | $size | $found |"
    done
done
