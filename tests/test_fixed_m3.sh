#!/bin/sh
# The fixed-point model on a Cortex-M3 without FPU (bench/fixed/):
# - no soft-float library function reachable from model_q_step or
#   model_q_evaluate (the control path), while the same analysis does find
#   them from model_q_init and from the float32 model_step (so it can see
#   them);
# - the image runs under QEMU, and its release hashes (every state of
#   every step of every preset, both integrators) equal the host's: the
#   fixed-point model gives the same bits on the board and on the host.
# The FPU-less board image (firmware/firmware_m3.mk, build/fw-m3/roll-m3.elf):
# - no soft-float routine reachable from the control tick's interrupt
#   (TICK_IRQ, its handler pointer resolved to control_tick) or the
#   UART's (UART_IRQ), by the same analysis on the linked image;
# - the analysis can fail: it refuses the unresolved indirect call, and it
#   finds soft float, with the path, where it is (the main loop's command
#   handling; a tick handler pointed at the parameter conversion);
# - the image is built for a core without FPU and links no heap;
# - the tick runs a release on the emulated M3 (bench/fixed/bench_tick_m3.c).
# The Cortex-M0 image of the model alone (bench/fixed/bench_m0.c): its
# release hashes equal the host's, and it has no long multiply or divide.
# Needs M3_ELF, HASH_HOST, FW_M3_ELF, M3_TICK_ELF and M0_ELF, and the M3
# board's TICK_IRQ, UART_IRQ and QEMU_MACHINE (its board.mk), from tests/fixed.mk.
passed=0
failed=0
check() { # name, status (0: pass)
    if [ "$2" -eq 0 ]; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL $1"
    fi
}
# The soft-float functions reachable, with their paths; the script's status.
walk() { bench/fixed/softfloat-calls.sh "$@" 2>/dev/null; }

for root in model_q_step model_q_evaluate; do
    found=$(walk "$M3_ELF" $root)
    status=$?
    [ -n "$found" ] && printf '%s reaches:\n%s\n' "$root" "$found"
    check "no soft-float call reachable from $root" "$status"
done
for root in model_q_init model_step; do
    walk "$M3_ELF" $root >/dev/null
    [ $? -eq 1 ]
    check "soft-float calls seen from $root" $?
done

board=$(bench/fixed/run-qemu.sh "$M3_ELF")
check "the M3 image runs to its end under QEMU" $?
printf '%s\n' "$board" | grep -q '^fixed-q31 poly5_ic1 rk4: instructions/step mean [0-9]'
check "the M3 image reports instructions per step" $?
board_hashes=$(printf '%s\n' "$board" | grep '^hash ')
host_hashes=$("$HASH_HOST")
[ -n "$board_hashes" ] && [ "$board_hashes" = "$host_hashes" ]
status=$?
[ $status -ne 0 ] && printf 'board:\n%s\nhost:\n%s\n' "$board_hashes" "$host_hashes"
check "release hashes equal on the M3 and on the host" $status


# The Cortex-M0 image (bench/fixed/bench_m0.c, QEMU microbit): built for
# ARMv6-M, with no long multiply or divide instruction anywhere (libgcc's
# routines instead), and every preset's release, both integrators, has the
# host's bits.
m0=$(bench/fixed/run-qemu.sh "$M0_ELF" microbit hash)
check "the M0 image runs its releases under QEMU microbit" $?
m0_hashes=$(printf '%s\n' "$m0" | grep '^hash ')
[ -n "$m0_hashes" ] && [ "$m0_hashes" = "$host_hashes" ]
status=$?
[ $status -ne 0 ] && printf 'M0:\n%s\nhost:\n%s\n' "$m0_hashes" "$host_hashes"
check "release hashes equal on the M0 and on the host" $status
arm-none-eabi-readelf -A "$M0_ELF" | grep -q 'Tag_CPU_arch: v6S-M$'
check "the M0 image is built for ARMv6-M" $?
! arm-none-eabi-objdump -d "$M0_ELF" | grep -Eq '[[:space:]](smull|umull|smlal|umlal|sdiv|udiv)[[:space:]]'
check "no long multiply or divide instruction in the M0 image" $?

found=$(walk -i "$TICK_IRQ:control_tick" "$FW_M3_ELF" "$TICK_IRQ" "$UART_IRQ")
status=$?
[ -n "$found" ] && printf '%s\n' "$found"
check "no soft-float routine reachable from the tick and UART interrupts" "$status"

walk -i "$TICK_IRQ:control_tick" "$FW_M3_ELF" app_q_control_tick >/dev/null
check "none from app_q_control_tick itself" $?

out=$(walk "$FW_M3_ELF" "$TICK_IRQ")
[ $? -eq 2 ] && printf '%s\n' "$out" | grep -q "^indirect branch in $TICK_IRQ"
check "an unresolved indirect call makes the walk refuse (status 2)" $?

out=$(walk "$FW_M3_ELF" app_q_background)
[ $? -eq 1 ] && printf '%s\n' "$out" | grep -Eq '^__aeabi_[a-z0-9]+: app_q_background -> .*__aeabi_'
check "soft float found from the main loop's commands, with its path" $?

out=$(walk -i "$TICK_IRQ:app_q_init" "$FW_M3_ELF" "$TICK_IRQ")
[ $? -eq 1 ] &&
    printf '%s\n' "$out" | grep -Eq "^__aeabi_[a-z0-9]+: $TICK_IRQ -> app_q_init -> "
check "a tick handler that converted parameters would fail, listing the path" $?

out=$(walk "$M3_ELF" model_step)
[ $? -eq 1 ] && printf '%s\n' "$out" | grep -q '^__aeabi_fmul: model_step'
check "the path is listed: model_step -> __aeabi_fmul" $?

attrs=$(arm-none-eabi-readelf -A "$FW_M3_ELF")
printf '%s\n' "$attrs" | grep -q 'Tag_CPU_arch: v7$' &&
    printf '%s\n' "$attrs" | grep -q 'Tag_CPU_arch_profile: Microcontroller' &&
    ! printf '%s\n' "$attrs" | grep -q 'Tag_FP_arch' &&
    ! printf '%s\n' "$attrs" | grep -q 'Tag_ABI_VFP_args'
check "built for ARMv7-M (the M3, not the M4F's v7E-M) without FPU or VFP ABI" $?

map=${FW_M3_ELF%.elf}.map
[ -f "$map" ] && ! grep -Eq '(^|[^A-Za-z0-9_])(_sbrk|malloc|free)([^A-Za-z0-9_]|$)' "$map"
check "the map links no heap" $?

# The tick itself on the emulated M3 (bench/fixed/bench_tick_m3.c): a
# release detected, no fault, every frame sent, the instructions reported.
tick_out=$(bench/fixed/run-qemu.sh "$M3_TICK_ELF")
check "the fixed-point tick runs a release under QEMU netduino2" $?
printf '%s\n' "$tick_out" | grep -q '^m3: releases detected 1, .* frames sent 3500, faults 0x00000000$'
check "one release detected, 3500 frames, no fault" $?
printf '%s\n' "$tick_out" | grep -q '^m3: fixed-point control tick during the release, max insns [0-9]'
check "the tick's instructions reported" $?

# The board image itself on QEMU netduino2 (the F205), never meant to exit:
# it boots on HSI, ticks and streams telemetry the host decoder accepts.
# QEMU's TIM3 free-runs instead of decoding quadrature, so the readings
# jump: the encoder fault latches (flag 64), servo off (mode 0).
work=$(mktemp -d "${TMPDIR:-/tmp}/test_fixed_m3.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
timeout 5 qemu-system-arm -M "$QEMU_MACHINE" -nographic -monitor none -icount shift=0,align=off,sleep=off \
    -serial "file:$work/m3.bin" -kernel "$FW_M3_ELF" >"$work/console" 2>&1
status=$?
"${ROLLSIM:-build/host/rollsim}" decode "$work/m3.bin" --out "$work/m3.csv" >"$work/decode.txt" 2>&1
frames=$(grep -v '^#' "$work/m3.csv" 2>/dev/null | sed 1d | wc -l)
last=$(tail -n 1 "$work/m3.csv" 2>/dev/null)
flags=${last##*,}
[ $status -eq 124 ] && [ "$frames" -ge 50 ] &&
    grep -q '0 dropped, 0 duplicated, 0 CRC failures' "$work/decode.txt" &&
    [ $((flags & 64)) -ne 0 ] && [ "$(echo "$last" | cut -d, -f6)" = 0 ]
check "roll-m3.elf boots on netduino2 and streams $frames valid frames; the encoder fault latches" $?

echo "test_fixed_m3: $passed/$((passed + failed)) tests ok"
[ "$failed" -eq 0 ]
