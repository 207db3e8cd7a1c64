#!/bin/sh
# make bench: run the board image under QEMU, then the host bench with the
# board's counts, then the memory and identification figures.
#   bench/run-bench.sh HOST_BENCH ARM_BUILD_DIR
host_bench=$1
arm_dir=$2
elf=$arm_dir/bench_board.elf

echo "machine: $(uname -m), $(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -n 1)," \
    "$(nproc) cores; $(arm-none-eabi-gcc --version | head -n 1); $(qemu-system-arm --version | head -n 1)"

# Run an M4F bench image; print what it wrote through semihosting (it
# bypasses stdout: a file chardev). -icount shift=0: 1 ns of virtual time per
# instruction, deterministic.
run_m4f() {
    out_file=$1.out
    rm -f "$out_file"
    timeout 300 qemu-system-arm -M netduinoplus2 -icount shift=0 \
        -semihosting-config enable=on,target=native,chardev=semihost \
        -chardev file,id=semihost,path="$out_file" -nographic -monitor none -serial null \
        -kernel "$1" || echo "$1: QEMU run failed (exit status $?)"
    tr -d '\r' < "$out_file"
}

board_out=
if command -v qemu-system-arm >/dev/null 2>&1; then
    board_out=$(run_m4f "$elf")
    printf '%s\n' "$board_out"
    fw_elf=$arm_dir/bench_fw.elf
    if [ -f "$fw_elf" ]; then
        run_m4f "$fw_elf" | grep -v '^board: calibration'
    else
        echo "fw: no firmware application in this tree (firmware/fwapp.mk): no control-tick count"
    fi
else
    echo "board: qemu-system-arm not installed: no instruction counts"
fi

mean_of() {
    printf '%s\n' "$board_out" | sed -n "s/^board: poly5_ic1 $1 insns\/step mean \([0-9.]*\).*/\1/p"
}
euler=$(mean_of euler)
rk4=$(mean_of rk4)

"$host_bench" ${euler:+--board-euler $euler} ${rk4:+--board-rk4 $rk4} || exit 1

# The limit: the firmware's stack region (_stack_size) where model_step runs
# on the board, else the bench image's free RAM above .bss.
symbol() { arm-none-eabi-nm "$1" | awk -v name="$2" '$3 == name { print $1 }'; }
if [ -f build/fw/roll.elf ]; then
    stack_limit=$((0x$(symbol build/fw/roll.elf _stack_size)))
else
    stack_limit=$((0x$(symbol "$elf" _stack_top) - 0x$(symbol "$elf" _stack_limit)))
fi
echo "memory: static worst-case stack of model_step (tools/stack-depth.sh on $elf):"
tools/stack-depth.sh -t model_step -l "$stack_limit" "$elf" "$arm_dir"/bench_board.map | grep -v '^PASS ' |
    sed 's/^/  /'
if [ -f firmware/firmware.mk ] && [ -f build/fw/roll.elf ]; then
    echo "memory: firmware image (arm-none-eabi-size build/fw/roll.elf):"
    arm-none-eabi-size build/fw/roll.elf
else
    echo "memory: build/fw/roll.elf absent: no firmware flash/RAM figures"
fi

# Identification wall time on four 3 s logs at 1 kHz (rollsim synth).
rollsim=${ROLLSIM:-build/host/rollsim}
has_command() { "$rollsim" --help 2>/dev/null | grep -q "^ *$1 "; }
if [ -x "$rollsim" ] && has_command identify && has_command trace && has_command synth; then
    work=$(mktemp -d) || exit 1
    trap 'rm -rf "$work"' EXIT
    now() { date +%s.%N; }
    elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
    "$rollsim" synth --preset poly5_ic1 --phi0 -1.12,1.02,-0.7,-0.89 --out-prefix "$work/log" \
        >/dev/null || echo "ident: synth failed"
    t0=$(now)
    "$rollsim" identify --log "$work/log1.csv" --log "$work/log2.csv" --log "$work/log3.csv" \
        --log "$work/log4.csv" --out "$work/fit.params" >"$work/identify.md" ||
        echo "ident: identify failed"
    t1=$(now)
    echo "ident: four 3 s logs at 1 kHz: identify $(elapsed "$t0" "$t1") s wall time"
    # trace (three fitted, one held out) on those logs, at the noise floor
    # (no candidate tried), and with Coulomb friction added (every candidate
    # fitted, cross-validated, stick-slip's trials): its CPU time on one
    # core (the children's user + system time that `times` prints last) and
    # the model steps it simulated, a figure no other load on the machine
    # moves. Goal (issue 11): at most 2 s.
    "$rollsim" synth --preset poly5_ic1 --phi0 -1.12,1.02,-0.7,-0.89 \
        --effect coulomb_friction=0.02 --out-prefix "$work/coulomb" >/dev/null ||
        echo "ident: synth failed"
    for set in log coulomb; do
        out=$( ("$rollsim" trace --log "$work/${set}1.csv" --log "$work/${set}2.csv" \
            --log "$work/${set}3.csv" --holdout "$work/${set}4.csv" --out "$work/trace_$set" 2>&1 ||
            echo "trace failed"; times) | tr '\n' ' ')
        cpu=$(printf '%s\n' "$out" | awk '{ t = 0; for (i = NF - 1; i <= NF; ++i) {
            split($i, a, "m"); t += a[1] * 60 + a[2] } printf "%.2f", t }')
        steps=$(printf '%s\n' "$out" | sed -n 's/.*; \([0-9]*\) model steps simulated, \([0-9]*\) with.*/\1 (\2 with sensitivities)/p')
        effect=$(printf '%s\n' "$out" | sed -n 's/.*: effect \([a-z_]*\).*/\1/p')
        case $set in log) what="the logs above" ;; *) what="with Coulomb friction 0.02 N m" ;; esac
        echo "ident: trace, $what: ${cpu} s CPU (goal <= 2 s on one core)," \
            "${steps:-?} model steps, effect ${effect:-? (trace failed: $out)}"
    done
    # T of those logs (poly5_ic1: 0.110 s): the sweep's, and the output-error
    # fit's with its interval and the RK4 steps per sample it simulated with.
    sweep_T=$(sed -n 's/.*at \*\*T = \([0-9.]*\) s\*\*.*/\1/p' "$work/identify.md" | head -n 1)
    oe_T=$(sed -n 's/.*multiples): \*\*T = \([0-9.]*\) s\*\*.*/\1/p' "$work/identify.md")
    oe_interval=$(sed -n 's/.*noise over \([0-9.]*\) \.\. \([0-9.]*\) s.*/\1 .. \2/p' "$work/identify.md")
    substeps=$(sed -n 's/^Simulation: RK4, \([0-9]*\) step.*/\1/p' "$work/identify.md")
    echo "ident: T of those logs (true 0.110 s): sweep ${sweep_T:-?} s, output error ${oe_T:-?} s" \
        "within ${oe_interval:-?} s, ${substeps:-?} RK4 steps per sample"
else
    echo "ident: rollsim identify/trace/synth absent: no identification wall times"
fi
