#!/bin/sh
# Worst-case stack depth of the board image against the stack the linker
# script reserves (_stack_size), from GCC's -fstack-usage reports and the
# call graph of the linked image (tests/stack_depth.awk). Also: no
# recursion, no dynamic frames, every indirect call accounted for.
# First the analysis is run on a small image built to break every rule, so
# that a check which cannot fail is caught here.
# Usage: gate_stack.sh ELF OBJDIR   (OBJDIR holds the image's .su files)
elf=$1
objdir=$2
here=$(dirname "$0")
passed=0
total=0
tally() { # ok-flag, description
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "FAIL: $2"; fi
}
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

# analyse ELF OBJDIR INDIRECT-FILE > report; exit status 1 on any FAIL.
analyse() {
    arm-none-eabi-objcopy -O binary -j .isr_vector "$1" "$tmp/vectors.bin" || return 2
    size=$(arm-none-eabi-nm "$1" | awk '$3 == "_stack_size" { print $1 }')
    {
        echo "@symbols"; arm-none-eabi-nm -n --defined-only "$1"
        echo "@su"; find "$2" -name '*.su' -exec cat {} +
        echo "@indirect"; cat "$3"
        echo "@vectors"; od -An -tx4 -v "$tmp/vectors.bin"
        echo "@disasm"; arm-none-eabi-objdump -d --no-show-raw-insn "$1"
        echo "@limits"; echo "stack_size $(printf '%d' "0x${size:-0}")"; echo "servo_off hal_servo_off_I"
    } > "$tmp/input"
    awk -f "$here/stack_depth.awk" "$tmp/input"
}

if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    echo "arm-none-eabi-gcc not installed (Debian package gcc-arm-none-eabi)"
    echo "gate_stack: 0/1 tests ok"
    exit 1
fi

# The rule breaker: recursion, a variable-length array, an unresolved
# indirect call, a 64-byte stack and a HardFault handler that leaves the
# servo as it was.
mkdir -p "$tmp/bad"
cat > "$tmp/bad/bad.c" <<'SRC'
extern char _stack_top[];
void Reset_Handler(void);
void Tick_Handler(void);
void (*volatile hook)(void);
int pong(volatile int *n);
__attribute__((noipa)) int ping(volatile int *n) { return *n > 0 ? (--*n, pong(n)) + 1 : 0; }
__attribute__((noipa)) int pong(volatile int *n) { return ping(n) * 3; }
__attribute__((noipa)) int scratch(int n) { volatile char b[n]; b[0] = 1; return b[0]; }
void Reset_Handler(void) { for (;;) { volatile int n = 3; (void)ping(&n); (void)scratch(40); } }
void Tick_Handler(void) { hook(); }
void hal_servo_off_I(void);
__attribute__((noipa)) void hal_servo_off_I(void) { hook = 0; }
void HardFault_Handler(void) { for (;;) { hook(); } }
void NMI_Handler(void) { hal_servo_off_I(); for (;;) { } }
__attribute__((section(".isr_vector"), used)) static void (*const table[4])(void) = {
    (void (*)(void))_stack_top, Reset_Handler, NMI_Handler, HardFault_Handler };
SRC
if (cd "$tmp/bad" && arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -O2 -fstack-usage -c bad.c &&
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -nostdlib -o bad.elf bad.o \
        -Wl,--section-start=.isr_vector=0x08000000 -Wl,-Ttext=0x08000100 \
        -Wl,--defsym=_stack_size=64 -Wl,--defsym=_stack_top=0x20000040) >"$tmp/bad/log" 2>&1; then
    : > "$tmp/bad/indirect"
    analyse "$tmp/bad/bad.elf" "$tmp/bad" "$tmp/bad/indirect" > "$tmp/bad/out"
    # ...and only the broken handler is named.
    grep -q "vector 3 HardFault_Handler calls nothing first" "$tmp/bad/out" && ! grep -q "vector 2 " "$tmp/bad/out"
    tally $? "the handler check names the wrong handlers: $(grep -A3 'servo off' "$tmp/bad/out")"
    for rule in "no recursion" "every reachable indirect call" "no dynamic stack frames" "within the reserved stack" "switch the servo off"; do
        grep -q "^FAIL .*$rule" "$tmp/bad/out"
        tally $? "the stack analysis does not catch a broken rule: $rule"
    done
else
    cat "$tmp/bad/log"
    tally 1 "could not build the rule-breaking image"
fi

if [ -z "$elf" ] || [ ! -f "$elf" ]; then
    echo "notice: no firmware image ${elf:-(none given)} in this tree yet; stack depth of the firmware not checked"
else
    analyse "$elf" "$objdir" "$here/stack_indirect.txt" > "$tmp/out"
    grep -v '^PASS ' "$tmp/out" | sed 's/^FAIL /FAIL: /'
    while read -r verdict _; do
        case $verdict in PASS) tally 0 "";; FAIL) tally 1 "(above)";; esac
    done < "$tmp/out"
    grep -q '^PASS ' "$tmp/out" || tally 1 "the analysis of $elf produced no checks"
fi
echo "gate_stack: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
