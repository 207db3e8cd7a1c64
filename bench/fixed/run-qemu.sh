#!/bin/sh
# Run a bench image under QEMU (by default netduino2: STM32F205, a
# Cortex-M3 without FPU; netduinoplus2 for an M4F image) and print what it
# wrote through semihosting. -icount shift=0 makes virtual time advance
# 1 ns per instruction: the counts are deterministic.
#   bench/fixed/run-qemu.sh ELF [MACHINE]
# Exit status: QEMU's (the image's own exit status through semihosting;
# 124 when the run timed out).
elf=$1
machine=${2:-netduino2}
out=$elf.out
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "run-qemu.sh: qemu-system-arm not installed" >&2
    exit 127
fi
rm -f "$out"
timeout 120 qemu-system-arm -M "$machine" -icount shift=0 \
    -semihosting-config enable=on,target=native,chardev=semihost \
    -chardev file,id=semihost,path="$out" -nographic -monitor none -serial null \
    -kernel "$elf"
status=$?
[ -f "$out" ] && tr -d '\r' < "$out"
exit $status
