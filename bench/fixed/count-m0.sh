#!/bin/sh
# Instructions of the fixed-point model on the emulated Cortex-M0 (QEMU
# microbit), counted exactly: bench/fixed/bench_m0.c's "count" job runs
# under -singlestep -d exec,nochain, where QEMU logs every instruction it
# executes with the function it belongs to, and each piece of work lies
# between a call of count_begin and one of count_end. The first window is
# empty and measures the marker calls' own cost, subtracted from the rest.
#   bench/fixed/count-m0.sh ELF
# Windows (bench_m0.c): empty, then per integrator (Euler, RK4) 20 steps
# and 20 evaluations of poly5_ic1 from its release (COUNTED_STEPS).
elf=$1
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "count-m0.sh: qemu-system-arm not installed" >&2
    exit 127
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/count-m0.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
mkfifo "$work/log"
awk -v per=20 '
function report(label, first,    i, sum, min, max, n) {
    sum = 0; min = -1; max = 0
    for (i = first; i < first + per; i++) {
        n = count[i] - count[0]
        sum += n; if (min < 0 || n < min) min = n; if (n > max) max = n
    }
    printf "m0: fixed-q31 poly5_ic1 %s mean %.1f min %d max %d\n", label, sum / per, min, max
}
$NF == "count_begin" && !inside { inside = 1; window++; next }
$NF == "count_begin" || $NF == "count_end" { if ($NF == "count_end") inside = 0; next }
inside { count[window - 1]++ }
END {
    if (window != 1 + 4 * per) { print "count-m0.sh: " window " windows, expected " 1 + 4 * per; exit 1 }
    report("euler: instructions/step", 1)
    report("euler: evaluation alone, instructions", 1 + per)
    report("rk4: instructions/step", 1 + 2 * per)
    report("rk4: evaluation alone, instructions", 1 + 3 * per)
}' < "$work/log" &
reader=$!
timeout 300 qemu-system-arm -M microbit -icount shift=0 -singlestep -d exec,nochain -D "$work/log" \
    -semihosting-config enable=on,target=native,chardev=semihost,arg=bench_m0,arg=count \
    -chardev file,id=semihost,path="$work/out" -nographic -monitor none -serial null -kernel "$elf"
status=$?
wait $reader || status=1
exit $status
