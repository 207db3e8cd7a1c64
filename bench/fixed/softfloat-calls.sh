#!/bin/sh
# The soft-float library functions reachable from ROOT in an ARM ELF: the
# call graph from the disassembly (bl, b and cbz/cbnz to another function),
# followed to every function it reaches. Prints each reachable
# floating-point helper (__aeabi_f*, __aeabi_d*, __aeabi_[ifu]*2[fd],
# __addsf3, ..., float libm) with the call path that reaches it:
#   __aeabi_fmul: ROOT -> f -> g -> __aeabi_fmul
#   bench/fixed/softfloat-calls.sh [-i CALLER:CALLEE]... ELF ROOT...
# An indirect call or jump (blx/bx to a register, a load into pc) makes
# the graph untrustworthy unless -i resolves it: CALLER's indirect
# branches go to CALLEE (e.g. the tick timer's handler to the tick
# function it was given). Several ROOTs are walked together.
# Exit status: 0 none reachable, 1 some reachable, 2 the graph cannot be
# trusted (a ROOT absent, or an unresolved indirect branch reachable).
resolved=
while [ "$1" = -i ]; do
    resolved="$resolved $2"
    shift 2
done
elf=$1
shift
roots="$*"
arm-none-eabi-objdump -d --no-show-raw-insn "$elf" | awk -v roots="$roots" -v resolved="$resolved" '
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
function path_to(f,    p) {
    p = f
    while (f in parent) { f = parent[f]; p = f " -> " p }
    return p
}
END {
    k = split(resolved, pairs, " ")
    for (j = 1; j <= k; j++) {
        colon = index(pairs[j], ":")
        caller = substr(pairs[j], 1, colon - 1)
        edges[caller] = edges[caller] " " substr(pairs[j], colon + 1)
        delete indirect[caller]
    }
    n = 0
    r = split(roots, root_list, " ")
    for (j = 1; j <= r; j++) {
        if (!(root_list[j] in seen)) { print "softfloat-calls: " root_list[j] " not in the image"; exit 2 }
        queue[++n] = root_list[j]; reached[root_list[j]] = 1
    }
    for (i = 1; i <= n; i++) {
        k = split(edges[queue[i]], next_fns, " ")
        for (j = 1; j <= k; j++) {
            if (!(next_fns[j] in reached)) {
                reached[next_fns[j]] = 1; parent[next_fns[j]] = queue[i]; queue[++n] = next_fns[j]
            }
        }
    }
    bad = 0; unsafe = 0
    for (i = 1; i <= n; i++) {
        f = queue[i]
        if (f in indirect) { print "indirect branch in " path_to(f) ":" indirect[f]; unsafe = 1 }
        if (f ~ /^__aeabi_(f|d|cf|cd|i2f|ui2f|l2f|ul2f|i2d|ui2d|l2d|ul2d)/ ||
            f ~ /^__[a-z]*(sf|df)[a-z0-9]*$/ ||
            f ~ /^(sin|cos|tan|atan|atan2|sqrt|floor|ceil|fabs|ldexp|frexp|remainder|fmod|exp|log|pow|round|lround|llround)f?$/) {
            print f ": " path_to(f); bad = 1
        }
    }
    printf "softfloat-calls: %d functions reachable from %s\n", n, roots > "/dev/stderr"
    exit unsafe ? 2 : bad
}'
