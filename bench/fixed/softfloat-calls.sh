#!/bin/sh
# The soft-float library functions reachable from ROOT in an ARM ELF: the
# call graph from the disassembly (bl, b and cbz/cbnz to another function),
# followed to every function it reaches. Prints the reachable functions
# that are floating-point helpers (__aeabi_f*, __aeabi_d*, __addsf3, ...,
# float libm).
#   bench/fixed/softfloat-calls.sh ELF ROOT
# Exit status: 0 none reachable, 1 some reachable, 2 the graph cannot be
# trusted (ROOT absent, or an indirect call or jump reachable).
elf=$1
root=$2
arm-none-eabi-objdump -d --no-show-raw-insn "$elf" | awk -v root="$root" '
/^[0-9a-f]+ <[^>]+>:$/ {
    fn = $2; gsub(/[<>:]/, "", fn); seen[fn] = 1; next
}
fn != "" && $2 ~ /^(bl|blx|b|b\.w|b\.n|beq|bne|bcs|bcc|bmi|bpl|bvs|bvc|bhi|bls|bge|blt|bgt|ble|cbz|cbnz)(\.w|\.n)?$/ {
    target = $NF
    if (target !~ /^<.*>$/) {
        if ($2 ~ /^blx/) { indirect[fn] = indirect[fn] " " $0 }
        next
    }
    gsub(/[<>]/, "", target); sub(/\+0x[0-9a-f]+$/, "", target)
    if (target != fn) { edges[fn] = edges[fn] " " target }
    next
}
fn != "" && $2 ~ /^bx/ && $3 != "lr" { indirect[fn] = indirect[fn] " " $0 }
# A load into pc from the stack is a return; from anywhere else a jump.
fn != "" && $2 ~ /^(mov|ldr)/ && $3 ~ /^pc,/ && $4 !~ /^\[sp/ { indirect[fn] = indirect[fn] " " $0 }
END {
    if (!(root in seen)) { print "softfloat-calls: " root " not in the image"; exit 2 }
    queue[1] = root; reached[root] = 1; n = 1
    for (i = 1; i <= n; i++) {
        k = split(edges[queue[i]], next_fns, " ")
        for (j = 1; j <= k; j++) {
            if (!(next_fns[j] in reached)) { reached[next_fns[j]] = 1; queue[++n] = next_fns[j] }
        }
    }
    bad = 0; unsafe = 0
    for (f in reached) {
        if (f in indirect) { print "indirect branch in " f ":" indirect[f]; unsafe = 1 }
        if (f ~ /^__aeabi_(f|d|cf|cd|i2f|ui2f|l2f|ul2f|i2d|ui2d|l2d|ul2d)/ ||
            f ~ /^__[a-z]*(sf|df)[a-z0-9]*$/ ||
            f ~ /^(sin|cos|tan|atan|atan2|sqrt|floor|ceil|fabs|ldexp|frexp|remainder|fmod|exp|log|pow|round|lround|llround)f?$/) {
            print f; bad = 1
        }
    }
    printf "softfloat-calls: %d functions reachable from %s\n", n, root > "/dev/stderr"
    exit unsafe ? 2 : bad
}'
