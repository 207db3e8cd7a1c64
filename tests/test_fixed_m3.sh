#!/bin/sh
# The fixed-point model on a Cortex-M3 without FPU (bench/fixed/):
# - no soft-float library function reachable from model_q_step or
#   model_q_evaluate (the control path), while the same analysis does find
#   them from model_q_init and from the float32 model_step (so it can see
#   them);
# - the image runs under QEMU, and its release hashes (every state of
#   every step of every preset, both integrators) equal the host's: the
#   fixed-point model gives the same bits on the board and on the host.
# Needs M3_ELF and HASH_HOST (tests/fixed.mk).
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
calls() { # root: prints the soft-float functions, returns the script's status
    bench/fixed/softfloat-calls.sh "$M3_ELF" "$1" 2>/dev/null
}

for root in model_q_step model_q_evaluate; do
    found=$(calls $root)
    status=$?
    [ -n "$found" ] && printf '%s reaches:\n%s\n' "$root" "$found"
    check "no soft-float call reachable from $root" "$status"
done
for root in model_q_init model_step; do
    calls $root >/dev/null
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

echo "test_fixed_m3: $passed/$((passed + failed)) tests ok"
[ "$failed" -eq 0 ]
