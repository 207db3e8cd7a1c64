#!/bin/sh
# rollsim console against the host build of the application behind a pty
# (fw_pty_board, real time, the wing a model): load a parameter file and
# check, on the board's side, that the active set equals it bit for bit;
# capture telemetry that decode and identify accept; refusals, bad input,
# Ctrl-C, a board that goes away during a wait.
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
BOARD=$BUILD/fw_pty_board
work=$(mktemp -d "${TMPDIR:-/tmp}/console_pty.XXXXXX") || exit 1
board_pid=
trap '[ -n "$board_pid" ] && kill "$board_pid" 2>/dev/null; rm -rf "$work"' EXIT INT TERM

passed=0
total=0
result() { # result STATUS DESCRIPTION
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "  FAIL: $2"; fi
}

# start_board ARGS...: the board in the background, its pty in $pty.
start_board() {
    "$BOARD" "$@" >"$work/board.out" 2>"$work/board.err" &
    board_pid=$!
    pty=
    for _ in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
        pty=$(head -n 1 "$work/board.out" 2>/dev/null)
        [ -n "$pty" ] && return 0
        sleep 0.1
    done
    return 1
}
stop_board() { wait "$board_pid" 2>/dev/null; board_status=$?; board_pid=; }

# A set unlike the board's preset in every group (tests/data/console.params).
cp tests/data/console.params "$work/set.params"
printf '# load, then 3 s of the wing let go\nstatus\nload %s\nwait 3\ncounters\n' \
    "$work/set.params" >"$work/load.txt"

start_board --seconds 30 --release-after 0.3 --expect "$work/set.params"
result $? "fw_pty_board opens a pty ($pty)"
"$ROLLSIM" console "$pty" --script "$work/load.txt" --capture "$work/cap.bin" \
    >"$work/load.out" 2>"$work/load.err"
status=$?
stop_board
result $status "console runs the script against the board: exit 0 (got $status)"
[ $status -eq 0 ] || sed 's/^/    /' "$work/load.err"
grep -q "^load: $work/set.params: 34 values read back equal, committed$" "$work/load.out"
result $? "load sends 34 values, each read back equal, and commits"
[ $board_status -eq 0 ] && grep -q 'the active set equals .* bit for bit' "$work/board.out"
result $? "the board's active set equals the file bit for bit (checked on the board's side)"
[ $board_status -eq 0 ] || sed 's/^/    /' "$work/board.err"
grep -q '^< ok status mode=off .* phi=-1\.1[0-9]*e+00 rate=' "$work/load.out"
result $? "the status reply shows the angle in decimal"
grep -q '^capture: [0-9]* frames, 0 dropped, 0 CRC failures$' "$work/load.err"
result $? "the capture ends with a progress line: frames, drops, CRC failures"

"$ROLLSIM" decode "$work/cap.bin" --out "$work/cap.csv" 2>"$work/decode.err"
result $? "rollsim decode reads the capture as a clean stream"
"$ROLLSIM" decode "$work/cap.bin" --out "$work/run.csv" --from-release 2>/dev/null &&
    [ "$(grep -v '^#' "$work/run.csv" | sed 1d | wc -l)" -ge 2500 ]
result $? "decode --from-release finds the release and at least 2.5 s of the run"
"$ROLLSIM" identify --log "$work/run.csv" --out "$work/id.params" >/dev/null 2>&1 &&
    grep -q '^T_s = ' "$work/id.params"
result $? "identify fits the captured run and writes a parameter set"

# What identify wrote goes back onto the board: the daily loop closed. The
# board runs the delay on its 1 ms tick (model_params_validate refuses a T
# that is not whole ticks), so T is put on that grid first.
awk -F' = ' '$1 == "T_s" { printf "T_s = %.3f\n", $2; next } { print }' "$work/id.params" \
    >"$work/id_ticks.params"
printf 'load %s\n' "$work/id_ticks.params" >"$work/reload.txt"
start_board --seconds 30 --expect "$work/id_ticks.params" &&
    "$ROLLSIM" console "$pty" --script "$work/reload.txt" >/dev/null 2>&1
status=$?
stop_board
[ $status -eq 0 ] && [ $board_status -eq 0 ]
result $? "the identified set loads back onto the board, bit for bit"

printf 'status\nfly\nstatus\n' >"$work/refused.txt"
start_board --seconds 30 &&
    "$ROLLSIM" console "$pty" --script "$work/refused.txt" >"$work/refused.out" 2>"$work/refused.err"
status=$?
stop_board
[ $status -eq 1 ] && grep -q "^rollsim console: $work/refused.txt:2: the board refused 'fly'$" \
    "$work/refused.err" && grep -q '^< err -1 unknown: .* | fly$' "$work/refused.out" &&
    [ "$(grep -c '^< ok status' "$work/refused.out")" -eq 2 ]
result $? "a refused line: exit 1, its script line named, the reply echoes it, the script goes on"

printf 'format = rollsim-params 1\norder = 5\nT_s = 0.1\ne0 = 1\n' >"$work/short.params"
printf 'load %s\n' "$work/short.params" >"$work/bad_load.txt"
start_board --seconds 30 &&
    "$ROLLSIM" console "$pty" --script "$work/bad_load.txt" >/dev/null 2>"$work/bad_load.err"
status=$?
kill "$board_pid" 2>/dev/null # it never heard from the host: it would wait
stop_board
[ $status -eq 1 ] && grep -q "bad_load.txt:1: load: $work/short.params:[0-9]*: " "$work/bad_load.err"
result $? "load of a bad parameter file: exit 1, the file and line named, nothing sent"

# Ctrl-C during an interactive capture: the log is kept and decodes.
mkfifo "$work/typed"
start_board --seconds 30
"$ROLLSIM" console "$pty" --capture "$work/int.bin" <"$work/typed" >/dev/null 2>"$work/int.err" &
console_pid=$!
exec 3>"$work/typed" # a terminal that types nothing
sleep 1
kill -INT "$console_pid"
wait "$console_pid"
status=$?
exec 3>&-
kill "$board_pid" 2>/dev/null
stop_board
[ $status -eq 0 ] && "$ROLLSIM" decode "$work/int.bin" --out "$work/int.csv" 2>/dev/null &&
    [ "$(grep -v '^#' "$work/int.csv" | sed 1d | wc -l)" -ge 500 ]
result $? "Ctrl-C ends an interactive capture cleanly: exit 0, the log kept and decodable"

# A board that goes away during a wait (its pty closes): the console ends
# there, exit 0, the capture kept; a command after it is not sent.
printf 'status\nwait 30\nstatus\n' >"$work/gone.txt"
start_board --seconds 1
start=$(date +%s)
"$ROLLSIM" console "$pty" --script "$work/gone.txt" --capture "$work/gone.bin" \
    >"$work/gone.out" 2>"$work/gone.err"
status=$?
took=$(( $(date +%s) - start ))
stop_board
[ $status -eq 0 ] && [ $took -lt 20 ] &&
    grep -q "^rollsim console: $work/gone.txt:2: wait: the device went away; the capture ends there$" \
        "$work/gone.err" &&
    [ "$(grep -c '^< ok status' "$work/gone.out")" -eq 1 ] &&
    "$ROLLSIM" decode "$work/gone.bin" --out "$work/gone.csv" 2>/dev/null
result $? "a board gone during a wait ends the console: exit 0 after ${took} s, capture decodable"

"$ROLLSIM" console >/dev/null 2>&1
result $(( $? == 2 ? 0 : 1 )) "no device: exit 2"
"$ROLLSIM" console "$work/missing-tty" 2>"$work/missing.err"
[ $? -eq 1 ] && grep -q "^rollsim console: $work/missing-tty: cannot open: No such file" "$work/missing.err"
result $? "a missing device: exit 1 (a failure, not a bad command line) and its name"
"$ROLLSIM" console "$work/set.params" 2>"$work/notty.err"
[ $? -eq 1 ] && grep -q "not a serial device" "$work/notty.err"
result $? "a file that is not a terminal: exit 1, said so"
"$ROLLSIM" console /dev/null --timeout 0 >/dev/null 2>&1
result $(( $? == 2 ? 0 : 1 )) "--timeout 0: exit 2"

echo "console_pty: $passed/$total tests ok"
[ $passed -eq $total ]
