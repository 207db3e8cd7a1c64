#!/bin/sh
# make bench-fixed: the fixed-point control tick on the Cortex-M3 without
# FPU (bench/fixed/bench_tick_m3.c) beside the float32 tick on the M4F
# (bench/board/bench_fw.c), both over a 3 s release of poly5_ic1 from
# -1.12 rad, in instructions under QEMU -icount.
#   bench/fixed/compare-ticks.sh M3_TICK_ELF [M4F_TICK_ELF]
# The M4F image's output is reused when make bench has just written it
# (ELF.out newer than the ELF), else the image is run on netduinoplus2.
m3_elf=$1
m4f_elf=$2
m3=$(bench/fixed/run-qemu.sh "$m3_elf") || { printf '%s\n' "$m3"; echo "compare-ticks: the M3 tick image failed"; exit 1; }
printf '%s\n' "$m3" | grep -v '^board: calibration'
m4f=
if [ -n "$m4f_elf" ] && [ -f "$m4f_elf" ]; then
    if [ -f "$m4f_elf.out" ] && [ "$m4f_elf.out" -nt "$m4f_elf" ]; then
        m4f=$(tr -d '\r' < "$m4f_elf.out")
    else
        m4f=$(bench/fixed/run-qemu.sh "$m4f_elf" netduinoplus2)
    fi
fi
figure() { # output, prefix: the number after it
    printf '%s\n' "$1" | sed -n "s/^$2\([0-9.]*\).*/\1/p" | head -n 1
}
m3_mean=$(figure "$m3" 'm3: fixed-point control tick during the release, mean insns ')
m3_max=$(figure "$m3" 'm3: fixed-point control tick during the release, max insns ')
m3_rest=$(figure "$m3" 'm3: fixed-point control tick at rest, mean insns ')
echo "control tick, instructions per tick over a 3 s release (poly5_ic1, -1.12 rad, 1 kHz):"
printf '  %-44s %10s %10s %10s\n' "" "mean" "max" "at rest"
if [ -n "$m4f" ]; then
    printf '  %-44s %10s %10s %10s\n' "M4F float32 (firmware/app.c, with look-ahead)" \
        "$(figure "$m4f" 'fw: control tick during the release, mean insns ')" \
        "$(figure "$m4f" 'fw: control tick during the release, max insns ')" \
        "$(figure "$m4f" 'fw: control tick at rest, mean insns ')"
    printf '  %-44s %10s %10s\n' "M4F float32, look-ahead off" \
        "$(figure "$m4f" 'fw: control tick with the look-ahead off, mean insns ')" \
        "$(figure "$m4f" 'fw: control tick with the look-ahead off, max insns ')"
else
    echo "  M4F float32: no bench image (bench/bench.mk's bench_fw.elf)"
fi
printf '  %-44s %10s %10s %10s\n' "M3 fixed q31 (app_q.c; look-ahead in main)" "$m3_mean" "$m3_max" \
    "$m3_rest"
