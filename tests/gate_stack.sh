#!/bin/sh
# The stack gate: tools/stack-depth.sh, the check every firmware link runs,
# first on a small image compiled to break every rule (each must be refused,
# so a check that cannot fail is caught here), then on the firmware images,
# whose figures it prints.
# Usage: FW_INDIRECT='CALLER:TARGET ...' gate_stack.sh [ELF]...
#   (FW_INDIRECT and the images: firmware/firmware.mk, via tests/gates.mk;
#   each image's .su files are found through its link map, ELF's .map)
here=$(dirname "$0")
check=$here/../tools/stack-depth.sh
passed=0
total=0
tally() { # ok-flag, description
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "FAIL: $2"; fi
}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gate_stack.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT

if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    echo "arm-none-eabi-gcc not installed (Debian package gcc-arm-none-eabi)"
    echo "gate_stack: 0/1 tests ok"
    exit 1
fi

# The rule breaker: recursion, a variable-length array, an indirect call
# nobody declared, a 64-byte stack and a HardFault handler that leaves the
# servo as it was.
mkdir -p "$tmp/bad"
cat > "$tmp/bad/bad.c" <<'SRC'
extern char _stack_top[];
void Reset_Handler(void);
void (*volatile hook)(void);
int pong(volatile int *n);
__attribute__((noipa)) int ping(volatile int *n) { return *n > 0 ? (--*n, pong(n)) + 1 : 0; }
__attribute__((noipa)) int pong(volatile int *n) { return ping(n) * 3; }
__attribute__((noipa)) int scratch(int n) { volatile char b[n]; b[0] = 1; return b[0]; }
void Reset_Handler(void) { for (;;) { volatile int n = 3; (void)ping(&n); (void)scratch(40); } }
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
    "$check" -s hal_servo_off_I "$tmp/bad/bad.elf" "$tmp/bad" > "$tmp/bad/out"
    [ $? -eq 1 ]
    tally $? "the stack check does not refuse the rule-breaking image with exit status 1"
    # ...and only the broken handler is named.
    grep -q "vector 3 HardFault_Handler calls nothing first" "$tmp/bad/out" && ! grep -q "vector 2 " "$tmp/bad/out"
    tally $? "the servo check names the wrong handlers: $(grep 'servo' "$tmp/bad/out")"
    for rule in "no recursion: ping > pong > ping" \
        "every indirect call reached has declared targets: HardFault_Handler (blx r3 at " \
        "no dynamic stack frames (VLA, alloca): scratch (dynamic" \
        "worst case within the stack of 64 bytes: " \
        "fault and default vectors call hal_servo_off_I first: "; do
        grep -qF "FAIL $rule" "$tmp/bad/out"
        tally $? "the stack check does not refuse a broken rule: $rule"
    done
    sed -n 's/^FAIL /rule breaker refused: /p' "$tmp/bad/out"
    # Without its .su reports the image is not guessed at.
    mkdir "$tmp/no-su"
    "$check" "$tmp/bad/bad.elf" "$tmp/no-su" > "$tmp/bad/no-su" 2>&1
    [ $? -eq 2 ] && grep -q "no .su reports in: $tmp/no-su" "$tmp/bad/no-su"
    tally $? "an image without .su reports is not refused with exit status 2: $(cat "$tmp/bad/no-su")"
else
    cat "$tmp/bad/log"
    tally 1 "could not build the rule-breaking image"
fi

[ $# -eq 0 ] && echo "notice: no firmware image in this tree yet; stack depth of the firmware not checked"
for elf in "$@"; do
    "$check" -i "$FW_INDIRECT" -s hal_servo_off_I "$elf" "${elf%.elf}.map" > "$tmp/out"
    status=$?
    # Every figure of the first image (the board's), the total of the others.
    figures='^(FAIL|thread|handler|worst case) '
    [ "$elf" = "$1" ] || figures='^(FAIL|worst case) '
    grep -E "$figures" "$tmp/out" | sed "s|^|$elf: |"
    while read -r verdict _; do
        case $verdict in PASS) tally 0 "";; FAIL) tally 1 "(above)";; esac
    done < "$tmp/out"
    [ "$status" -eq 0 ] && grep -q '^PASS worst case' "$tmp/out"
    tally $? "$elf: the stack check did not run to its end (exit status $status)"
done
echo "gate_stack: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
