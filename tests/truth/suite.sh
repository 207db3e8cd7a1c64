#!/bin/sh
# The scored suite of rollsim trace on independent truth (docs/trace-suite.md).
#
#   tests/truth/suite.sh              every case of cases.txt: the score table
#                                     and the totals (make trace-suite)
#   tests/truth/suite.sh --gate       the gate of make test: the cases marked
#                                     gate must pass, and no no-effect set
#                                     marked gate or fdr may name an effect;
#                                     prints the tally
#   tests/truth/suite.sh --only A,B   just those cases
#
# BUILD (build/host) holds rollsim and truth/truthgen, truth/truthscore;
# JOBS (2) cases run at once; KEEP=DIR keeps the logs and trace outputs;
# RESCORE=1 with KEEP scores what DIR holds again without running anything.
BUILD=${BUILD:-build/host}
JOBS=${JOBS:-2}
here=$(dirname "$0")
ROLLSIM=$BUILD/rollsim
GEN=$BUILD/truth/truthgen
SCORE=$BUILD/truth/truthscore

# One case (the fields of its cases.txt line less GATE) into $2/NAME.row.
if [ "$1" = --one ]; then
    work=$2
    set -- $3
    name=$1 preset=$2 seed=$3 excite=$4
    shift 4
    effects=
    for e in "$@"; do
        [ "$e" = none ] || effects="$effects --effect $e"
    done
    dir=$work/$name
    mkdir -p "$dir"
    if [ -n "$RESCORE" ] && [ -s "$dir/$name.truth" ]; then
        status=$(cat "$dir/trace.status" 2>/dev/null || echo 0)
    else
        # shellcheck disable=SC2086
        if ! "$GEN" --case "$name" --preset "$preset" --seed "$seed" --excite "$excite" --out "$dir" \
            $effects 2>"$dir/gen.err"; then
            printf 'ROW\t%s\t%s\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t0\t0\t0\t0\tFAIL\ttruthgen failed: %s\n' \
                "$name" "$excite" "$(tr '\n' ' ' <"$dir/gen.err")" >"$work/$name.row"
            exit 0
        fi
        "$ROLLSIM" trace --log "$dir/${name}1.csv" --log "$dir/${name}2.csv" --holdout "$dir/${name}3.csv" \
            --out "$dir/trace" >"$dir/trace.out" 2>"$dir/trace.err"
        status=$?
        echo $status >"$dir/trace.status"
    fi
    if [ $status -ne 0 ] || [ ! -s "$dir/trace/summary.json" ]; then
        set -- --failed "rollsim trace exit $status: $(head -c 200 "$dir/trace.err" | tr '\n' ' ')"
    else
        set -- "$dir/trace/summary.json"
    fi
    "$SCORE" "$dir/$name.truth" "$@" >"$work/$name.row" 2>"$dir/score.err" ||
        printf 'ROW\t%s\t%s\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t0\t0\t0\t0\tFAIL\ttruthscore failed: %s\n' \
            "$name" "$excite" "$(tr '\n' ' ' <"$dir/score.err")" >"$work/$name.row"
    exit 0
fi

mode=table
only=
case $1 in
--gate) mode=gate ;;
--only) only=$2 ;;
"") ;;
*) echo "usage: $0 [--gate | --only NAME,NAME...]" >&2; exit 2 ;;
esac
for tool in "$ROLLSIM" "$GEN" "$SCORE"; do
    if [ ! -x "$tool" ]; then
        echo "$0: $tool not built (make $tool)" >&2
        [ $mode = gate ] && echo "trace_suite_gate: 0/1 tests ok"
        exit 1
    fi
done
if [ -n "$KEEP" ]; then
    work=$KEEP
    mkdir -p "$work"
else
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
fi

# The selected lines: NAME GATE PRESET SEED EXCITATION EFFECTS...
sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/cases.txt" | awk -v mode=$mode -v only="$only" '
    BEGIN { n = split(only, o, ","); for (i = 1; i <= n; ++i) want[o[i]] = 1 }
    only != "" { if ($1 in want) print; next }
    mode == "gate" { if ($2 == "gate" || $2 == "fdr") print; next }
    { print }' >"$work/selected"
if [ ! -s "$work/selected" ]; then
    echo "$0: no case selected" >&2
    exit 2
fi
awk '{ $2 = ""; print }' "$work/selected" |
    xargs -P "$JOBS" -I{} "$0" --one "$work" "{}"
# Rows in the order of cases.txt, each with its gate mark.
while read -r name gate rest; do
    kind=effect
    [ "${rest##* }" = none ] && kind=none
    if [ -s "$work/$name.row" ]; then
        sed "s/^ROW\t/ROW\t$gate\t$kind\t/" "$work/$name.row"
    else
        printf 'ROW\t%s\t%s\t%s\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t-\t0\t0\t0\t0\tFAIL\tno result\n' "$gate" "$kind" "$name"
    fi
done <"$work/selected" >"$work/rows"
awk -v mode=$mode -f "$here/table.awk" "$work/rows"
