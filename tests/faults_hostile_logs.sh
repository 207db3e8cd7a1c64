#!/bin/sh
# Numerically hostile rig logs through rollsim simulate --input, identify
# and trace: a constant angle, a single sample, angles of 1e30 rad, a NaN,
# and ten million samples. Each command must end within its time limit
# with either a result (exit 0, finite numbers) or an error (non-zero exit,
# a message, no output left behind). The ten-million-sample log also runs
# under a 1 GiB address-space limit in the plain build (ASan reserves more
# address space than that for itself).
# Uses $BUILD/rollsim (BUILD=build/host or build/asan).
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
T=$(mktemp -d "${TMPDIR:-/tmp}/hostile_logs.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
passed=0
total=0
result() { # STATUS DESCRIPTION
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "  FAIL: $2"; fi
}

header() { printf '# rollrig-log 1\n# sample_hz=1000\nt_s,phi_rad,u_Nm\n'; }
{ header; awk 'BEGIN { for (i = 0; i < 3000; i++) printf "%.3f,-1.12,0\n", i / 1000 }'; } >"$T/const.csv"
{ header; echo '0,-1.12,0'; } >"$T/single.csv"
{ header; awk 'BEGIN { for (i = 0; i < 3000; i++) printf "%.3f,%s,0\n", i / 1000, (i % 2 ? "1e30" : "-1e30") }'; } >"$T/huge.csv"
{ header; printf '0,-1.12,0\n0.001,-1.11,0\n0.002,nan,0\n'; } >"$T/nan.csv"
{ header; printf '0,-1.12,0\n0.001,-1.11,1e999\n'; } >"$T/overflow.csv"
"$ROLLSIM" synth --preset poly5_ic1 --phi0 0.9 --out-prefix "$T/good" >/dev/null 2>&1
result $? "synth makes the hold-out log"

# fails NAME LIMIT_S WANT_FRAGMENT OUTPUT rollsim-args...: within LIMIT_S,
# a non-zero exit, a message holding WANT_FRAGMENT on stderr, and OUTPUT
# absent.
fails() {
    name=$1; limit=$2; want=$3; out=$4; shift 4
    rm -rf "$out"
    timeout "$limit" "$ROLLSIM" "$@" >"$T/stdout" 2>"$T/stderr"
    status=$?
    if [ $status -eq 0 ] || [ $status -eq 124 ] || [ $status -ge 128 ]; then
        result 1 "$name: exit status $status (0 is no error, 124 the $limit s limit, 128+ a signal)"
        sed 's/^/    /' "$T/stderr" | head -5
    elif [ ! -s "$T/stderr" ] || ! grep -qF -- "$want" "$T/stderr"; then
        result 1 "$name: stderr lacks '$want': $(head -3 "$T/stderr")"
    elif [ -e "$out" ]; then
        result 1 "$name: left $out behind"
    else
        result 0 "$name"
    fi
}

# cmd_args COMMAND LOG OUT: the command line of one of the three on LOG.
cmd_args() {
    case $1 in
    simulate) echo "simulate --preset poly5_ic1 --input $2 --out $3" ;;
    identify) echo "identify --log $2 --out $3" ;;
    trace) echo "trace --log $2 --holdout $T/good1.csv --out $3" ;;
    esac
}

for cmd in simulate identify trace; do
    # The reader's errors reach every command with file and line.
    fails "$cmd: NaN angle" 60 "nan.csv:6: phi_rad" "$T/out" $(cmd_args $cmd "$T/nan.csv" "$T/out")
    fails "$cmd: torque beyond a double" 60 "overflow.csv:5: u_Nm" "$T/out" \
        $(cmd_args $cmd "$T/overflow.csv" "$T/out")
    fails "$cmd: a single sample" 60 "" "$T/out" $(cmd_args $cmd "$T/single.csv" "$T/out")
done

fails "simulate: a single sample names the log" 60 "single.csv: one sample" "$T/out" \
    $(cmd_args simulate "$T/single.csv" "$T/out")

# Huge angles: simulate starts at the log's first angle and stops when the
# state is non-finite; the fits find nothing to fit.
fails "simulate: angles of 1e30 rad" 60 "non-finite" "$T/out" simulate --preset poly5_ic1 --input "$T/huge.csv" --out "$T/out"
fails "identify: angles of 1e30 rad" 120 "identify:" "$T/out" identify --log "$T/huge.csv" --out "$T/out"
fails "trace: angles of 1e30 rad" 120 "trace:" "$T/out" trace --log "$T/huge.csv" --holdout "$T/good1.csv" --out "$T/out"

# A constant angle: the simulation has a result (the log drives only the
# torque); the fits have no motion to fit and say so.
timeout 60 "$ROLLSIM" simulate --preset poly5_ic1 --input "$T/const.csv" --out "$T/const_sim.csv" 2>"$T/stderr"
status=$?
rows=$(sed 1d "$T/const_sim.csv" 2>/dev/null | wc -l)
bad=$(sed 1d "$T/const_sim.csv" 2>/dev/null | grep -ciE 'nan|inf')
[ $status -eq 0 ] && [ "$rows" -ge 3000 ] && [ "$bad" -eq 0 ]
result $? "simulate: a constant-angle log gives a finite result ($rows rows, exit $status)"
fails "identify: a constant angle" 120 "rank deficient" "$T/out" identify --log "$T/const.csv" --out "$T/out"
fails "trace: a constant angle" 120 "rank deficient" "$T/out" trace --log "$T/const.csv" --holdout "$T/good1.csv" --out "$T/out"

# Ten million samples (2.8 h at 1 kHz): read, then refused with a reason,
# in bounded time; in the plain build, also in bounded memory.
{ printf '# rollrig-log 1\n# sample_hz=1000\n# encoder_cpr=16384\nt_s,enc_counts,u_Nm\n'
  awk 'BEGIN { for (i = 0; i < 10000000; i++) printf "%.3f,%d,0\n", i / 1000, (i / 7) % 4096 - 2920 }'
} >"$T/big.csv"
limit_memory=""
[ "$BUILD" = build/host ] && limit_memory="ulimit -v 1048576;"
for cmd in simulate identify trace; do
    case $cmd in
    simulate) args="simulate --preset poly5_ic1 --input $T/big.csv --out $T/out" want="more than" ;;
    identify) args="identify --log $T/big.csv --out $T/out" want="10000000 samples" ;;
    trace) args="trace --log $T/big.csv --holdout $T/good1.csv --out $T/out" want="10000000 samples" ;;
    esac
    rm -f "$T/out"
    sh -c "$limit_memory exec timeout 120 $ROLLSIM $args" >"$T/stdout" 2>"$T/stderr"
    status=$?
    [ $status -ne 0 ] && [ $status -ne 124 ] && [ $status -lt 128 ] && grep -q "$want" "$T/stderr" &&
        [ ! -e "$T/out" ]
    result $? "$cmd: ten million samples refused within 120 s${limit_memory:+ and 1 GiB} (exit $status: $(head -c 160 "$T/stderr"))"
done

# A run that dies in the middle of writing its output (here: the file-size
# limit, whose signal kills the process the moment the write passes it)
# leaves the previous output as it was: the write went to a temporary file.
for cmd in simulate identify; do
    case $cmd in
    simulate) args="simulate --preset poly5_ic1 --phi0 -1.12 --t-end 3 --out $T/kept" ;;
    identify) args="identify --log $T/good1.csv --out $T/kept --t-grid 0.1:0.01:0.12 --no-refine" ;;
    esac
    echo "previous, complete" >"$T/kept"
    sh -c "ulimit -f 1; exec timeout 120 $ROLLSIM $args" >/dev/null 2>&1
    status=$?
    [ $status -ne 0 ] && [ "$(cat "$T/kept")" = "previous, complete" ]
    result $? "$cmd killed while writing (exit $status): the previous output intact"
    rm -f "$T"/kept.tmp-*
done

echo "faults_hostile_logs: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
