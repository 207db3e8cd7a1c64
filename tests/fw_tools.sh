#!/bin/sh
# The firmware's workflow targets (firmware/firmware.mk):
#  - make hex: a well-formed Intel HEX (every record's checksum) whose data,
#    placed at its addresses, is roll.bin's bytes there (from the board's
#    flash address, FLASH_ADDRESS);
#  - make flash: runs st-flash (or FLASH_TOOL=openocd) with the image, here
#    a stand-in that records its arguments; a missing tool names its Debian
#    package, fails and leaves build/fw untouched; an unknown tool is refused;
#  - make debug: QEMU halted at reset with a gdb server, the gdb-multiarch
#    line printed; gdb-multiarch attaches in batch mode and reads, through
#    the server, the reset vector and the first word of Reset_Handler, both
#    checked against the image (nm and roll.bin), and the halted pc; and
#    the restart count of a QEMU system reset (the .noinit record kept);
#  - make help lists the targets.
# FLASH_ADDRESS and OPENOCD_TARGET: the board's (its board.mk, via
# firmware/firmware.mk).
# Skips with a notice without arm-none-eabi-gcc; the debug part without
# qemu-system-arm or gdb-multiarch.
MAKE=${MAKE:-make}
: "${FLASH_ADDRESS:?the board's flash address (board.mk)}" "${OPENOCD_TARGET:?the board's OpenOCD target}"
passed=0
total=0
result() { # STATUS DESCRIPTION: STATUS 0 passes
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "  FAIL: $2"; fi
}
check() { desc=$1; shift; "$@"; result $? "$desc"; }
finish() { echo "fw_tools: $passed/$total tests ok"; exit 0; }

if ! command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    echo "fw_tools: skipped: arm-none-eabi-gcc not installed"
    finish
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/fw-tools.XXXXXX") || exit 1
debug_pid=""
cleanup() {
    [ -n "$debug_pid" ] && kill -- "-$debug_pid" 2>/dev/null
    rm -rf "$work"
}
trap cleanup EXIT INT TERM
mk() { "$MAKE" --no-print-directory "$@"; }

# --- make help
mk help >"$work/help" 2>&1
for t in firmware hex flash debug qemu-test test demo bench size; do
    check "make help lists $t" grep -q "^  $t " "$work/help"
done

# --- make hex
# roll.bin too: the comparison below must not meet a bin older than the elf.
mk hex build/fw/roll.bin >/dev/null 2>&1
result $? "make hex"
# objcopy ends records with CR LF, as the format's origin did.
tr -d '\r' <build/fw/roll.hex >"$work/roll.hex"
hex="$work/roll.hex"
check "every record well formed with a valid checksum" awk '
    function h(s) { return index("0123456789ABCDEF", toupper(s)) - 1 }
    !/^:[0-9A-Fa-f]+$/ || length($0) % 2 == 0 { exit 1 }
    { sum = 0; for (i = 2; i < length($0); i += 2) sum += 16 * h(substr($0, i, 1)) + h(substr($0, i + 1, 1))
      if (sum % 256 != 0) exit 1
      n = 16 * h(substr($0, 2, 1)) + h(substr($0, 3, 1)); if (length($0) != 11 + 2 * n) exit 1 }
    END { if (NR == 0 || $0 !~ /^:00000001FF/) exit 1 }' "$hex"
# Each data byte at its address, against roll.bin at that offset (the bin
# fills the gaps between sections, which the HEX leaves out).
awk '
    function h(s) { return index("0123456789ABCDEF", toupper(s)) - 1 }
    function byte(k) { return 16 * h(substr($0, k, 1)) + h(substr($0, k + 1, 1)) }
    { n = byte(2); addr = 256 * byte(4) + byte(6); type = byte(8) }
    type == 4 { base = 65536 * (256 * byte(10) + byte(12)); next }
    type == 0 { for (i = 0; i < n; i++) printf "%d %02x\n", base + addr + i, byte(10 + 2 * i) }' \
    "$hex" >"$work/hex.bytes"
check "HEX data starts at $FLASH_ADDRESS" test "$(head -n 1 "$work/hex.bytes" | cut -d' ' -f1)" = $((FLASH_ADDRESS))
od -An -v -tx1 build/fw/roll.bin | tr -s ' ' '\n' | sed '/^$/d' >"$work/bin.bytes"
check "HEX data equals roll.bin at its addresses ($(wc -l <"$work/hex.bytes") bytes)" awk '
    NR == FNR { bin[NR - 1] = $1; n = NR; next }
    { off = $1 - 134217728; if (off < 0 || off >= n || bin[off] != $2) bad = 1; count++ }
    END { exit bad || count == 0 }' "$work/bin.bytes" "$work/hex.bytes"

# --- make flash
ls -l --time-style=full-iso build/fw >"$work/before"
mk flash ST_FLASH="$work/none/st-flash" >"$work/out" 2>&1
result $((! $?)) "flash without st-flash fails"
check "names the package stlink-tools" grep -q "Debian package stlink-tools" "$work/out"
mk flash FLASH_TOOL=openocd OPENOCD="$work/none/openocd" >"$work/out" 2>&1
result $((! $?)) "flash without openocd fails"
check "names the package openocd" grep -q "Debian package openocd" "$work/out"
ls -l --time-style=full-iso build/fw >"$work/after"
check "build/fw untouched by the refusals" cmp -s "$work/before" "$work/after"
mk flash FLASH_TOOL=jlink >"$work/out" 2>&1
result $((! $?)) "unknown FLASH_TOOL refused"
check "lists the valid tools" grep -q "not one of st-flash, openocd" "$work/out"
mkdir "$work/bin"
for tool in st-flash openocd; do
    printf '#!/bin/sh\nprintf "%%s\\n" "$@" >%s/%s.args\n' "$work" "$tool" >"$work/bin/$tool"
    chmod +x "$work/bin/$tool"
done
mk flash ST_FLASH="$work/bin/st-flash" >"$work/out" 2>&1
result $? "flash with st-flash"
check "st-flash --reset write build/fw/roll.bin $FLASH_ADDRESS" test \
    "$(tr '\n' ' ' <"$work/st-flash.args")" = "--reset write build/fw/roll.bin $FLASH_ADDRESS "
mk flash FLASH_TOOL=openocd OPENOCD="$work/bin/openocd" >"$work/out" 2>&1
result $? "flash with openocd"
check "openocd programs, verifies and resets roll.elf" grep -qx \
    "program build/fw/roll.elf verify reset exit" "$work/openocd.args"
check "openocd is given the board's target, $OPENOCD_TARGET" grep -qx "$OPENOCD_TARGET" "$work/openocd.args"

# --- make debug
if ! command -v qemu-system-arm >/dev/null 2>&1 || ! command -v gdb-multiarch >/dev/null 2>&1; then
    echo "fw_tools: debug part skipped: qemu-system-arm or gdb-multiarch not installed" \
        "(apt-get install qemu-system-arm gdb-multiarch)"
    finish
fi
port=$((20000 + $$ % 20000))
setsid "$MAKE" --no-print-directory debug DEBUG_PORT=$port DEBUG_SERIAL=null \
    >"$work/debug.out" 2>&1 </dev/null &
debug_pid=$!
reset=$(nm build/fw/roll.elf | awk '$3 == "Reset_Handler" { print $1 }')
attached=1
for _ in $(seq 50); do
    if gdb-multiarch -nx --batch -ex "target remote localhost:$port" \
        -ex 'printf "pc %x\n", $pc' \
        -ex 'printf "vector %x\n", *(unsigned int *)0x08000004' \
        -ex 'printf "symbol %x\n", (unsigned int)&Reset_Handler' \
        -ex 'printf "word %08x\n", *(unsigned int *)&Reset_Handler' \
        -ex 'break app_background' -ex continue \
        -ex "printf \"boot 1 restarts %u\\n\", 'reset.c'::info.restarts" \
        -ex 'monitor system_reset' -ex continue \
        -ex "printf \"boot 2 restarts %u\\n\", 'reset.c'::info.restarts" \
        -ex kill build/fw/roll.elf >"$work/gdb.out" 2>&1 &&
        grep -q '^word ' "$work/gdb.out"; then
        attached=0
        break
    fi
    sleep 0.2
done
result $attached "gdb-multiarch attaches to make debug in batch mode"
check "make debug prints the gdb-multiarch line" grep -qF \
    "gdb-multiarch build/fw/roll.elf -ex 'target remote localhost:$port'" "$work/debug.out"
# nm gives a Thumb function's address with bit 0 set; gdb without it.
r=$(printf '%d' "0x$reset")
check "gdb reads symbol Reset_Handler at $reset" grep -qx "symbol $(printf '%x' $((r & ~1)))" \
    "$work/gdb.out"
check "reset vector in target memory = Reset_Handler | 1" grep -qx "vector $(printf '%x' $((r | 1)))" \
    "$work/gdb.out"
check "halted at reset: pc = Reset_Handler" grep -qx "pc $(printf '%x' $((r & ~1)))" "$work/gdb.out"
# The word at Reset_Handler in the image, little-endian, from roll.bin.
want=$(od -An -v -tx1 -j $(((r & ~1) - FLASH_ADDRESS)) -N 4 build/fw/roll.bin |
    awk '{ print $4 $3 $2 $1 }')
check "memory read through the server = roll.bin ($want)" grep -qx "word $want" "$work/gdb.out"
# QEMU keeps RAM across a system reset, as the chip does: the image's
# .noinit record must survive it and count the restart.
check "first boot from zeroed RAM: 0 restarts" grep -qx "boot 1 restarts 0" "$work/gdb.out"
check "after a system reset: 1 restart (.noinit kept)" grep -qx "boot 2 restarts 1" "$work/gdb.out"
for _ in $(seq 50); do
    kill -0 "$debug_pid" 2>/dev/null || break
    sleep 0.1
done
kill -0 "$debug_pid" 2>/dev/null
result $((! $?)) "gdb's kill ends the debug session"
[ $attached -eq 0 ] || cat "$work/gdb.out" "$work/debug.out"
finish
