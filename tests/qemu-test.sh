#!/bin/sh
# qemu-test: the board's replay image (build/fw/roll-replay.elf) runs a
# 3.5 s rig log under QEMU's model of its board (netduinoplus2); its telemetry
# must be bit-identical, tick by tick, to the host build of the same
# firmware code on the same log (build/host/fw_replay, on the log as a rig-log
# CSV). Also checks that the comparison notices a difference, the stack
# high-water mark, the fault paths, and that the emulated board ends with
# the right status on a missing or truncated log.
#
# Skips, with a notice, when qemu-system-arm or arm-none-eabi-gcc is absent.
# Prints "qemu-test: P/T tests ok"; exit status 0 when all pass.
# QEMU_MACHINE: QEMU's model of the board (its board.mk, via
# firmware/firmware.mk).
HOST=${BUILD:-build/host}
case $HOST in build/asan) HOST=build/host ;; esac
IMAGE=build/fw/roll-replay.elf
QEMU=qemu-system-arm
MACHINE=${QEMU_MACHINE:?QEMU_MACHINE: QEMU model of the board (board.mk)}

if ! command -v "$QEMU" >/dev/null 2>&1 || ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    echo "qemu-test: skipped: $QEMU or arm-none-eabi-gcc not installed"
    echo "qemu-test: 0/0 tests ok"
    exit 0
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/qemu-test.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM

passed=0
total=0
result() { # result STATUS DESCRIPTION: STATUS 0 passes
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then
        passed=$((passed + 1))
        echo "  ok  : $2"
    else
        echo "  FAIL: $2"
    fi
}

# run_board LOG SERIAL [COMMANDS]: the emulated board on LOG (and the
# recorded COMMANDS), telemetry into SERIAL, its console into
# SERIAL.console; returns the emulator's exit status.
# -icount with sleep=off: virtual time follows the instruction count, so
# every tick has the same budget however loaded the host is, and idle time
# costs nothing.
run_board() {
    timeout 120 "$QEMU" -M "$MACHINE" -nographic -monitor none \
        -icount shift=0,align=off,sleep=off \
        -serial "file:$2" \
        -semihosting-config "enable=on,target=native,arg=roll-replay,arg=$1${3:+,arg=$3}" \
        -kernel "$IMAGE" >"$2.console" 2>&1
}

TICKS=3500
"$HOST/replaylog" "$work/log.rrpl" --csv "$work/log.csv" --duration 3.5
result $? "replaylog writes a 3.5 s, 1 kHz log (poly5_ic1 released from -1.12 rad)"

"$HOST/replaylog" "$work/converted.rrpl" --from-log "$work/log.csv" &&
    cmp -s "$work/log.rrpl" "$work/converted.rrpl"
result $? "replaylog --from-log turns the rig-log CSV back into the same replay log"

# Commands during the run: a chirp identification run, then the closed-loop
# hold, then a status query. The board gets them by control tick, the host
# build at tick / 1000 s, so both act on each at the same tick.
cat >"$work/commands.txt" <<'END'
400 mode chirp 0.5 1 20 1.0
401 start
1500 stop
1600 mode hold -0.2
1601 start
2600 stop
2700 status
END
awk '{ t = $1 / 1000; $1 = ""; printf "%.3f%s\n", t, $0 }' "$work/commands.txt" >"$work/script.txt"

run_board "$work/log.rrpl" "$work/board.bin" "$work/commands.txt"
status=$?
result $status "the emulated board runs the log and exits with status 0 at its end"
[ $status -eq 0 ] || sed 's/^/    /' "$work/board.bin.console"

# The replay reports the stack high-water mark at the end. It runs no
# command, so half the region stays margin for the paths it does not reach.
stack=$(sed -n 's/^roll-replay: end of log; stack used \([0-9]*\) of \([0-9]*\) bytes$/\1 \2/p' \
    "$work/board.bin.console")
used=${stack% *}
size=${stack#* }
[ -n "$stack" ] && [ $((2 * used)) -le "$size" ]
result $? "the stack high-water mark (${used:-?} of ${size:-?} bytes) stays under half the stack region"

"$HOST/fw_replay" "$work/log.csv" "$work/host.bin" --commands "$work/script.txt"
result $? "the host build (fw_replay) runs the same log and commands"

"$HOST/tlm_compare" "$work/board.bin" "$work/host.bin" $TICKS >"$work/compare.txt" 2>&1
status=$?
sed 's/^/  /' "$work/compare.txt"
result $status "board and host telemetry and replies: complete and bit-identical for all $TICKS ticks"

# The flight-log path: rollsim decode turns the board's telemetry into a
# rig-log CSV, one row per tick.
"$HOST/rollsim" decode "$work/board.bin" --out "$work/board.csv" >"$work/decode.txt" 2>&1 &&
    [ "$(grep -v '^#' "$work/board.csv" | sed 1d | wc -l)" -eq $TICKS ]
result $? "rollsim decode writes the board's telemetry as a CSV of $TICKS rows"

# The 16-bit counter wrapping: 0.5 s at rest, a steady roll of 60 counts
# per tick (23 rad/s) for 1.5 s, past 65536 counts, and back at 45 per tick.
awk 'BEGIN { printf "# rollrig-log 1\n# sample_hz=1000\n# encoder_cpr=16384\nt_s,enc_counts\n"
             c = 0
             for (k = 0; k < 4000; ++k) {
                 if (k >= 500 && k < 2000) c += 60; else if (k >= 2000) c -= 45
                 printf "%.3f,%d\n", k / 1000, c
             } }' >"$work/wrap.csv"
"$HOST/replaylog" "$work/wrap.rrpl" --from-log "$work/wrap.csv" &&
    run_board "$work/wrap.rrpl" "$work/wrap-board.bin" &&
    "$HOST/fw_replay" "$work/wrap.csv" "$work/wrap-host.bin" &&
    "$HOST/tlm_compare" "$work/wrap-board.bin" "$work/wrap-host.bin" 4000 --wrap >"$work/wrap.txt" 2>&1
status=$?
grep -E 'board: (encoder|[0-9]+ NaN)' "$work/wrap.txt"
[ $status -eq 0 ] || sed 's/^/  /' "$work/wrap.txt"
result $status "a roll past the 16-bit counter both ways: board and host bit-identical"

# One sample changed: tick 2000's count set to 0 on the host side.
awk -F, 'BEGIN { OFS = "," } /^#/ || !header { if (!/^#/) header = 1; print; next }
         { if (row++ == 2000) $2 = 0; print }' "$work/log.csv" >"$work/bumped.csv"
"$HOST/fw_replay" "$work/bumped.csv" "$work/bumped.bin" --commands "$work/script.txt" &&
    ! "$HOST/tlm_compare" "$work/board.bin" "$work/bumped.bin" $TICKS >"$work/bumped.txt" 2>&1 &&
    grep -q 'first difference: record 2000 (tick 2000)' "$work/bumped.txt"
result $? "the comparison finds a one-sample change, at tick 2000"

run_board "$work/missing.rrpl" "$work/missing.bin"
status=$?
grep -q 'cannot open the replay log' "$work/missing.bin.console"
result $(( status == 2 ? $? : 1 )) "a missing log: status 2 (initialisation failed) and a message (got $status)"

head -c $((20 + 4 * 600)) "$work/log.rrpl" >"$work/short.rrpl"
run_board "$work/short.rrpl" "$work/short.bin"
status=$?
result $(( status == 6 ? 0 : 1 )) "a log shorter than its header says: status 6 (got $status)"

printf '10 status\n5 status\n' >"$work/disordered.txt"
run_board "$work/log.rrpl" "$work/disordered.bin" "$work/disordered.txt"
status=$?
grep -q 'command lines need increasing ticks' "$work/disordered.bin.console"
result $(( status == 6 ? $? : 1 )) "commands out of tick order: status 6 and a message (got $status)"

# The flash image itself (build/fw/roll.elf), never meant to exit: it must
# boot, fall back to HSI, tick and stream valid telemetry. QEMU's TIM3
# free-runs instead of decoding quadrature, so the encoder readings jump:
# the firmware must latch the encoder fault and keep the servo off.
timeout 5 "$QEMU" -M "$MACHINE" -nographic -monitor none -icount shift=0,align=off,sleep=off \
    -serial "file:$work/real.bin" -kernel build/fw/roll.elf >"$work/real.console" 2>&1
status=$?
"$HOST/rollsim" decode "$work/real.bin" --out "$work/real.csv" >"$work/real.txt" 2>&1
frames=$(grep -v '^#' "$work/real.csv" 2>/dev/null | sed 1d | wc -l)
last=$(tail -n 1 "$work/real.csv" 2>/dev/null)
flags=${last##*,}
[ $status -eq 124 ] && [ "$frames" -ge 50 ] &&
    grep -q '0 dropped, 0 duplicated, 0 CRC failures' "$work/real.txt" &&
    [ $((flags & 64)) -ne 0 ] && [ "$(echo "$last" | cut -d, -f6)" = 0 ]
result $? "the flash image boots and streams $frames valid frames; the free-running TIM3 latches an encoder fault, servo off"

# rollsim console on the flash image's USART through a pty: a parameter
# set loaded with each value read back bit for bit, the active slot
# switched, and a capture that decodes as a clean stream.
cp tests/data/console.params "$work/console.params"
# wait 0.5: the USART drops what comes before the board has set it up
printf 'wait 0.5\nstatus\nload %s\nstatus\nwait 1\ncounters\n' "$work/console.params" >"$work/console.txt"
timeout 60 "$QEMU" -M "$MACHINE" -nographic -monitor none -icount shift=0,align=off,sleep=off \
    -serial pty -kernel build/fw/roll.elf >"$work/pty.console" 2>&1 &
qemu_pid=$!
pty=
for _ in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
    pty=$(sed -n 's/^char device redirected to \(\/dev\/[^ ]*\) .*/\1/p' "$work/pty.console")
    [ -n "$pty" ] && break
    sleep 0.1
done
"$HOST/rollsim" console "$pty" --script "$work/console.txt" --capture "$work/console.bin" \
    --timeout 10 >"$work/console.out" 2>"$work/console.err"
status=$?
kill "$qemu_pid" 2>/dev/null
wait "$qemu_pid" 2>/dev/null
[ $status -eq 0 ] &&
    grep -q "^load: $work/console.params: 34 values read back equal, committed$" "$work/console.out" &&
    [ "$(grep -c '^< ok status .* slot=0 ' "$work/console.out")" -eq 1 ] &&
    [ "$(grep -c '^< ok status .* slot=1 ' "$work/console.out")" -eq 1 ]
result $? "rollsim console on the emulated board's pty ($pty): the set loads, read back bit for bit, slot 0 -> 1"
[ $status -eq 0 ] || sed 's/^/    /' "$work/console.err"
"$HOST/rollsim" decode "$work/console.bin" --out "$work/console.csv" >"$work/console.dec" 2>&1 &&
    [ "$(grep -v '^#' "$work/console.csv" | sed 1d | wc -l)" -ge 500 ] &&
    grep -q ' 38 replies, 0 dropped, 0 duplicated, 0 CRC failures, 0 resyncs' "$work/console.dec"
result $? "the console's capture of the board decodes as a clean stream with all 38 replies"

# Parameters in flash under QEMU, which models no flash controller (its
# registers read 0, the flash stays as loaded): the image boots on the
# preset, the store's sectors reading 0, and `save` fails at once with an
# error reply instead of hanging, the board answering on. Commands go in
# on stdin, a pair every half second so that some arrive after the boot.
(for k in 1 2 3 4 5 6 7 8; do sleep 0.5; printf 'save\nstatus\n'; done) |
    timeout 5 "$QEMU" -M "$MACHINE" -nographic -monitor none -icount shift=0,align=off,sleep=off \
        -serial stdio -kernel build/fw/roll.elf >"$work/save.bin" 2>"$work/save.console"
"$HOST/rollsim" decode "$work/save.bin" --out "$work/save.csv" --replies >"$work/save.txt" 2>&1
awk '/: err -12 flash: save: erase A: verify -19 \| save$/ { saves++; next }
     /: ok save/ { bad++ }
     / params=preset store=magic,magic$/ { if (saves) answered++ }
     END { exit !(saves >= 1 && answered >= 1 && !bad) }' "$work/save.txt"
status=$?
[ $status -eq 0 ] || sed 's/^/    /' "$work/save.txt"
result $status "under QEMU the image boots on the preset and save answers 'err -12 flash: save: erase A: verify -19 | save' at once"

# The fault paths of the vector table (tests/fw_fault_probe.c).
for probe in "fault 3 HardFault" "irq 4 an unhandled interrupt" "return 5 main returning"; do
    set -- $probe
    want=$2
    what=$(echo "$probe" | cut -d' ' -f3-)
    timeout 60 "$QEMU" -M "$MACHINE" -nographic -monitor none -serial null \
        -semihosting-config "enable=on,target=native,arg=probe,arg=$1" \
        -kernel build/fw/fault-probe.elf >"$work/probe.console" 2>&1
    status=$?
    result $(( status == want ? 0 : 1 )) "$what halts the board with status $want (got $status)"
done

echo "qemu-test: $passed/$total tests ok"
[ $passed -eq $total ]
