#!/bin/sh
# Run a bench image under QEMU (by default netduino2: STM32F205, a
# Cortex-M3 without FPU; netduinoplus2 for an M4F image, microbit for the
# Cortex-M0 image) and print what it wrote through semihosting, the ARGs
# as its command line. -icount shift=0 makes virtual time advance 1 ns
# per instruction: the counts are deterministic.
#   bench/fixed/run-qemu.sh ELF [MACHINE [ARG...]]
# Exit status: QEMU's (the image's own exit status through semihosting;
# 124 when the run timed out).
elf=$1
machine=${2:-netduino2}
[ $# -ge 2 ] && shift 2 || shift $#
semihosting=enable=on,target=native,chardev=semihost
for arg in "${elf##*/}" "$@"; do
    [ $# -gt 0 ] && semihosting="$semihosting,arg=$arg"
done
out=$elf.out
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "run-qemu.sh: qemu-system-arm not installed" >&2
    exit 127
fi
rm -f "$out"
timeout 120 qemu-system-arm -M "$machine" -icount shift=0 \
    -semihosting-config "$semihosting" \
    -chardev file,id=semihost,path="$out" -nographic -monitor none -serial null \
    -kernel "$elf"
status=$?
[ -f "$out" ] && tr -d '\r' < "$out"
exit $status
