#!/bin/sh
# The control tick of the M4 image reaches no soft-float routine (the FPU
# is single precision: a double, floor() or model_params_validate would be
# one): the main loop validates a parameter set once and hands the tick
# its constants (model_prepare / model_start). Before that change the
# tick reached model_params_validate > floor > __aeabi_dcmpgt on a reset
# or a parameter switch. The walk is bench/fixed/softfloat-calls.sh's.
# Usage: FW_INDIRECT='CALLER:TARGET ...' TICK_IRQ=HANDLER gate_tick_calls.sh ELF
#   (both from the board's board.mk, via tests/gates.mk)
here=$(dirname "$0")
elf=$1
if [ -z "$elf" ] || [ ! -f "$elf" ] || [ -z "$TICK_IRQ" ] || ! command -v arm-none-eabi-objdump >/dev/null 2>&1; then
    echo "gate_tick_calls: no image or no arm-none-eabi-objdump: nothing checked"
    echo "gate_tick_calls: 0/1 tests ok"
    exit 1
fi
resolved=
for pair in $FW_INDIRECT; do
    resolved="$resolved -i $pair"
done
# shellcheck disable=SC2086
found=$("$here/../bench/fixed/softfloat-calls.sh" $resolved "$elf" "$TICK_IRQ")
status=$?
if [ "$status" -ne 0 ]; then
    echo "FAIL: $elf: the control tick reaches soft-float code (status $status):"
    printf '%s\n' "$found"
    echo "gate_tick_calls: 0/1 tests ok"
    exit 1
fi
echo "$elf: the control tick reaches no soft-float routine"
echo "gate_tick_calls: 1/1 tests ok"
