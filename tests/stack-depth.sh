#!/bin/sh
# stack-depth: tools/stack-depth.awk on small call graphs in GCC's
# -fcallgraph-info=su format, with depths worked out by hand.
# Prints "stack-depth: P/T tests ok".
work=$(mktemp -d "${TMPDIR:-/tmp}/stack-depth.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
passed=0
total=0
result() {
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); echo "  ok  : $2"; else echo "  FAIL: $2"; fi
}
node() { printf 'node: { title: "%s" label: "%s\\nx.c:1:1\\n%s bytes (%s)" }\n' "$1" "$1" "$2" "$3"; }
edge() { printf 'edge: { sourcename: "%s" targetname: "%s" label: "x.c:2:2" }\n' "$1" "$2"; }
check() { # check LIMIT HANDLERS INDIRECT FILE: the tool's status, output in FILE.out
    awk -f tools/stack-depth.awk -v limit="$1" -v thread=Reset_Handler -v handlers="$2" \
        -v indirect="$3" "$4" >"$4.out" 2>&1
}

# Thread: Reset 8 > main 16 > {a 100, b 40 > c 50}: 124. Handler: isr 8 >
# (indirect) x.c:tick 0 > a 100: 108 + 108 frame = 216. Total 340.
{
    echo 'graph: { title: "x.c"'
    node Reset_Handler 8 static; node main 16 static; node a 100 static
    node b 40 static; node c 50 static; node isr 8 static; node x.c:tick 0 static
    edge Reset_Handler main; edge main a; edge main b; edge b c
    edge isr __indirect_call; edge x.c:tick a
    echo '}'
} >"$work/good.ci"
check 340 isr isr:x.c:tick "$work/good.ci"
result $? "a graph whose worst case (340 bytes) fits a 340-byte stack passes"
grep -q 'Reset_Handler *124 bytes' "$work/good.ci.out" && grep -q 'isr *216 bytes' "$work/good.ci.out" &&
    grep -q 'worst case 340 of 340' "$work/good.ci.out"
result $? "thread 124, handler 216 with its exception frame, total 340"
check 339 isr isr:x.c:tick "$work/good.ci"
[ $? -ne 0 ] && grep -q 'too small' "$work/good.ci.out"
result $? "the same graph fails a 339-byte stack"
check 4096 isr "" "$work/good.ci"
[ $? -ne 0 ] && grep -q 'unresolved indirect call in isr' "$work/good.ci.out"
result $? "an indirect call nobody resolved fails"

{
    echo 'graph: { title: "r.c"'
    node Reset_Handler 8 static; node f 16 static; node g 16 static
    edge Reset_Handler f; edge f g; edge g f
    echo '}'
} >"$work/recursive.ci"
check 4096 "" "" "$work/recursive.ci"
[ $? -ne 0 ] && grep -q 'recursion through' "$work/recursive.ci.out"
result $? "recursion fails"

{
    echo 'graph: { title: "d.c"'
    node Reset_Handler 8 static; node v 32 dynamic,bounded; edge Reset_Handler v
    echo '}'
} >"$work/dynamic.ci"
check 4096 "" "" "$work/dynamic.ci"
[ $? -ne 0 ] && grep -q 'v has a (dynamic,bounded) frame' "$work/dynamic.ci.out"
result $? "a dynamic frame (alloca, VLA) fails"

echo "stack-depth: $passed/$total tests ok"
[ $passed -eq $total ]
