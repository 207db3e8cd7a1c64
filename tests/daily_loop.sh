#!/bin/sh
# The daily loop of README.md, its ten lines as written, end to end: synth
# -> trace -> compare on a held-out log -> rollsim console loads the traced
# set onto the board (read back bit for bit) and captures -> decode ->
# compare. The board is the firmware under QEMU's netduinoplus2 on a pty:
# the flash image (build/fw/roll.elf) takes the load; the replay image
# (build/fw/roll-replay.elf, the same application with the encoder fed from
# a rig log) is the rig that flies, its log a release the trace never saw.
# The lines are checked to stand in README.md verbatim and run from those
# strings. Only what a test cannot do is replaced: line 1's `make` (make
# test has built everything), `make flash` (QEMU starts the image) and
# /dev/ttyUSB0 (QEMU's pty); out/ is a fresh directory.
#
# Skips, with a notice, when qemu-system-arm or arm-none-eabi-gcc is absent.
# Prints "daily_loop: P/T tests ok"; exit status 0 when all pass.
HOST=${BUILD:-build/host}
case $HOST in build/asan) HOST=build/host ;; esac
QEMU=qemu-system-arm
if ! command -v "$QEMU" >/dev/null 2>&1 || ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    echo "daily_loop: skipped: $QEMU or arm-none-eabi-gcc not installed"
    echo "daily_loop: 0/0 tests ok"
    exit 0
fi
top=$(pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/daily_loop.XXXXXX") || exit 1
qemu_pid=
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$work"' EXIT INT TERM

. "$top/tests/support/checks.sh"
result() { # result STATUS DESCRIPTION: STATUS 0 passes
    if [ "$1" -eq 0 ]; then ok; echo "  ok  : $2"; else bad "$2"; fi
}
show() { sed 's/^/    /' "$@" | head -n 20; }
# fit_pct SUMMARY.json: the fit over every log, % (compare's summary: one
# log, so the second fit_pct after the run's)
fit_pct() { json_num "$1" fit_pct 2; }
at_least() { [ -n "$1" ] && ! less "$1" "$2"; }

# start_board IMAGE [SEMIHOSTING-ARGS]: the image under QEMU, its USART on a
# pty ($pty). Virtual time follows the instruction count (qemu-test.sh).
start_board() {
    timeout 120 "$QEMU" -M netduinoplus2 -nographic -monitor none \
        -icount shift=0,align=off,sleep=off -serial pty \
        ${2:+-semihosting-config "enable=on,target=native,$2"} \
        -kernel "$top/$1" >"$work/qemu.out" 2>&1 &
    qemu_pid=$!
    pty=
    for _ in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
        pty=$(sed -n 's/^char device redirected to \(\/dev\/[^ ]*\) .*/\1/p' "$work/qemu.out")
        [ -n "$pty" ] && break
        sleep 0.1
    done
    # a board just booted: the console waits to hear from it (docs/host-tools.md)
    [ -n "$pty" ]
}
stop_board() { kill "$qemu_pid" 2>/dev/null; wait "$qemu_pid" 2>/dev/null; qemu_pid=; }

# The README's ten lines, as this test runs them: each must stand in
# README.md's daily-loop code block verbatim (four spaces in), so that the
# two cannot drift apart.
line1='make host firmware && mkdir -p out && R=build/host/rollsim'
line2='$R synth --preset poly5_ic1 --effect coulomb_friction=0.05 \'
line3='    --phi0 -1.12,1.02,-0.7 --out-prefix out/rig      # or logs captured on the rig'
line4='$R trace --log out/rig1.csv --log out/rig2.csv --holdout out/rig3.csv --out out/trace'
line5='$R compare --params out/trace/params_after.txt --log out/rig3.csv --out out/compare'
line6='make flash                                           # the image onto the board'
line7="printf 'load out/trace/params_after.txt\\nwait 30\\n' >out/board.txt   # then release the wing"
line8='$R console /dev/ttyUSB0 --script out/board.txt --capture out/flight.bin'
line9='$R decode out/flight.bin --out out/run1.csv --from-release   # telemetry -> rig log'
line10='$R compare --params out/trace/params_after.txt --log out/run1.csv --out out/flight'
missing=
for n in 1 2 3 4 5 6 7 8 9 10; do
    eval "text=\$line$n"
    grep -qxF "    $text" "$top/README.md" || missing="$missing $n"
done
[ -z "$missing" ]
result $? "the ten lines run here are README.md's daily loop, verbatim${missing:+ (not in README.md: line$missing)}"
# line 8 on QEMU's pty
console_line() { printf '%s\n' "$line8" | sed "s|/dev/ttyUSB0|$pty|"; }

cd "$work" || exit 1
# line 1 without its make (make test built everything), rollsim of this build
mkdir -p out && R=$top/$HOST/rollsim

# --- lines 2-5: synth, trace, compare on the held-out log --------------------
eval "$line2
$line3" >"$work/synth.out" 2>&1
result $? "synth writes out/rig1.csv .. out/rig3.csv"
eval "$line4" >"$work/trace.out" 2>&1
status=$?
T_s=$(sed -n 's/^T_s = //p' out/trace/params_after.txt 2>/dev/null)
result $status "trace fits the set out/trace/params_after.txt (T_s = $T_s s)"
[ $status -eq 0 ] || show "$work/trace.out"
eval "$line5" >"$work/compare.out" 2>&1 &&
    at_least "$(fit_pct out/compare/summary.json)" 99
result $? "compare on the held-out log: fit $(fit_pct out/compare/summary.json) % (>= 99)"

# --- lines 6-8 on the flash image: load, read back, commit -------------------
# line 6: the image starts under QEMU
start_board build/fw/roll.elf
result $? "the flash image boots under QEMU, its USART on $pty"
eval "$line7"
# line 8: this board never flies (QEMU's TIM3 free-runs): once the set is
# in, it is switched off, which ends the wait
eval "$(console_line)" >"$work/load.out" 2>"$work/load.err" &
console_pid=$!
for _ in $(seq 1 300); do
    grep -qs '^load: ' "$work/load.out" && break
    sleep 0.1
done
stop_board
wait "$console_pid"
status=$?
[ $status -eq 0 ] &&
    grep -q '^load: out/trace/params_after.txt: 34 values read back equal, committed$' \
        "$work/load.out" &&
    grep -q "^< ok param T_s 0x" "$work/load.out" && grep -q '^< ok commit' "$work/load.out"
result $? "console loads the traced set onto roll.elf: 34 values read back bit for bit, committed (exit $status)"
[ $status -eq 0 ] || show "$work/load.err"
grep -q '^capture: [1-9][0-9]* frames, 0 dropped, 0 CRC failures$' "$work/load.err" &&
    $R decode out/flight.bin --out "$work/board.csv" >"$work/board.dec" 2>&1
result $? "its capture: $(sed -n 's/^capture: //p' "$work/load.err"), a clean stream"

# --- lines 8-10 on the rig: the replay image flies a release it never saw ----
# The truth of line 2 released from 0.9 rad, 1.5 s, after 5 s held still:
# the load and its commit must end before the release (a commit restarts
# the estimate), and QEMU runs the idle board ahead of real time while a
# loaded machine slows the console.
$R synth --preset poly5_ic1 --effect coulomb_friction=0.05 --phi0 0.9 --duration 1.5 \
    --out-prefix "$work/held" >/dev/null 2>&1 &&
    awk -F, -v rest=5000 '/^#/ || /^t_s/ { print; next }
        !held { for (i = 0; i < rest; i++) printf "%.3f,%s,0\n", i / 1000, $2; held = 1 }
        { printf "%.3f,%s,%s\n", $1 + rest / 1000, $2, $3 }' "$work/held1.csv" >"$work/rig.csv" &&
    "$top/$HOST/replaylog" "$work/rig.rrpl" --from-log "$work/rig.csv" >/dev/null 2>&1 &&
    start_board build/fw/roll-replay.elf "arg=roll-replay,arg=$work/rig.rrpl"
result $? "the replay board flies a held-out release (0.9 rad) under QEMU on $pty"
eval "$(console_line)" >"$work/flight.out" 2>"$work/flight.err"
status=$?
stop_board
[ $status -eq 0 ] &&
    grep -q '^load: out/trace/params_after.txt: 34 values read back equal, committed$' \
        "$work/flight.out" &&
    grep -q 'board.txt:2: wait: the device went away; the capture ends there$' "$work/flight.err" &&
    grep -q '^capture: [1-9][0-9]* frames, 0 dropped, 0 CRC failures$' "$work/flight.err"
result $? "console loads, captures the flight, ends with the board: $(sed -n 's/^capture: //p' "$work/flight.err") (exit $status)"
[ $status -eq 0 ] || show "$work/flight.err"
eval "$line9" >"$work/decode.out" 2>&1
status=$?
first=$(grep -v '^#' out/run1.csv 2>/dev/null | sed -n 2p | cut -d, -f1,2)
rows=$(grep -v '^#' out/run1.csv 2>/dev/null | sed 1d | wc -l)
# 0.9 rad is 2347 counts of 16384; the flight is 1.5 s at 1 kHz, 1501 rows
[ $status -eq 0 ] && [ "$first" = "0,2347" ] && [ "$rows" -ge 1495 ] && [ "$rows" -le 1505 ]
result $? "decode --from-release: the flight from its release ($first: 0.9 rad), $rows rows of 1501"
[ $status -eq 0 ] || show "$work/decode.out"
eval "$line10" >"$work/flight_compare.out" 2>&1 &&
    at_least "$(fit_pct out/flight/summary.json)" 99 && [ -f out/flight/run1.svg ]
result $? "compare on the flight: fit $(fit_pct out/flight/summary.json) % (>= 99), plot written"
[ -f out/flight/summary.json ] || show "$work/flight_compare.out"

echo "daily_loop: $pass/$total tests ok"
[ "$pass" -eq "$total" ]
