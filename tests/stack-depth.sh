#!/bin/sh
# stack-depth: the stack check's engine (tools/stack-depth.awk) on hand-made
# images whose depths are worked out in their headers: tests/data/stack-nested.txt
# passes at exactly its worst case, and each broken rule, made by editing
# one line of it, is refused with its own message.
# Prints "stack-depth: P/T tests ok".
work=$(mktemp -d "${TMPDIR:-/tmp}/stack-depth.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
nested=tests/data/stack-nested.txt
passed=0
total=0
result() {
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); echo "  ok  : $2"; else echo "  FAIL: $2"; fi
}
# run NAME SED-SCRIPT: the engine on the nested image edited by SED-SCRIPT;
# its output in $work/NAME, its exit status returned.
run() {
    sed "$2" "$nested" >"$work/$1.txt" || return 99
    awk -f tools/stack-depth.awk "$work/$1.txt" >"$work/$1" 2>&1
}
# refused NAME SED-SCRIPT MESSAGE: exit status 1 and MESSAGE on a FAIL line.
refused() {
    run "$1" "$2"
    status=$?
    [ "$status" -eq 1 ] && grep -q "^FAIL $3" "$work/$1" && [ "$(grep -c '^FAIL' "$work/$1")" -eq 1 ]
    result $? "$1 is refused: FAIL $3"
    [ "$status" -eq 1 ] || cat "$work/$1"
}

run good ''
result $? "the nested image passes at its worst case, 528 of 528 bytes"
grep -q '^thread Reset_Handler: 112 bytes: Reset_Handler(8) > main(16) > b(40) > memfoo(48)$' "$work/good"
result $? "thread 112 bytes through the frame read from code (memfoo 48), path printed"
grep -q '^handler isr: 68 + 108 exception frame: isr(8) > tick(0) > a(60)$' "$work/good"
result $? "the handler follows its declared indirect call and the tail call: 68 + 108"
[ "$(grep -c '^handler [A-Za-z]* (Default_Handler): 12 + 108 ' "$work/good")" -eq 2 ]
result $? "NMI and HardFault on one function still nest as two handlers"
grep -q '^worst case 528 of 528 bytes' "$work/good"
result $? "worst case 528 bytes"

refused over_limit 's/^stack_size 528$/stack_size 527/' \
    'worst case within the stack of 527 bytes: 528 bytes needed'
refused undeclared '/^isr tick$/d' \
    'every indirect call reached has declared targets: isr (blx r3 at 8000196)'
grep -q '^worst case at least 468 of 528 bytes, .* (a check above failed)$' "$work/undeclared"
result $? "without its indirect call the figure (468) is marked incomplete"
refused absent_target 's/^isr tick$/isr tick gone/' 'every declared indirect target is in the image: isr:gone'
refused dynamic 's/^\(x.c:4:6:b.40.\)static$/\1dynamic,bounded/' \
    'no dynamic stack frames (VLA, alloca): b (dynamic,bounded)'
refused unreadable 's/sub\tsp, #16/mov\tsp, r0/' \
    'frames without .su read from their code: memfoo: mov sp, r0 at 8000176'
refused unknown_call 's/bl\.w\t8000170 <memfoo>/bl.w\t8000010 <elsewhere>/' \
    'every call lands in a known function: b->8000010'
refused servo_late 's/bl\.w\t80001c0 <servo_off_I>/nop.w/' \
    'fault and default vectors call servo_off_I first: vector 2 Default_Handler calls nothing first'
refused below_su 's/^\(x.c:3:6:a.\)60/\164/; s/^stack_size 528$/stack_size 532/' \
    'frames read from code are at least the .su figure wherever both exist: a: code 60 < .su 64'

awk -f tools/stack-depth.awk tests/data/stack-recursion.txt >"$work/recursion" 2>&1
status=$?
[ "$status" -eq 1 ] && grep -q '^FAIL no recursion: f > g > f$' "$work/recursion"
result $? "recursion through a tail call is refused: FAIL no recursion: f > g > f"

run root 's/^stack_size 528$/stack_size 528\nthread main/'
[ $? -eq 0 ] && grep -q '^worst case 104 of 528 bytes$' "$work/root" && ! grep -q '^handler' "$work/root"
result $? "a named root alone (main: 104 bytes), no handlers"

echo "stack-depth: $passed/$total tests ok"
[ $passed -eq $total ]
