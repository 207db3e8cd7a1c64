#!/bin/sh
# Worst-case stack depth of a linked Cortex-M image, checked against the
# stack it reserves: the one stack check of the project (firmware links,
# tests/gate_stack.sh, make bench). The rules are in tools/stack-depth.awk.
#
#   tools/stack-depth.sh [options] ELF SU...
#     SU      the image's -fstack-usage reports: .su files, directories
#             searched for them, or the image's link map (-Wl,-Map: the .su
#             beside every object it loaded; exact where object directories
#             are shared by several images)
#     -l N    the stack in bytes (default: the image's _stack_size symbol)
#     -i LIST the image's indirect calls, "CALLER:TARGET ..." (static
#             functions by their plain name); an indirect call not declared
#             here fails the check
#     -t FN   the depth of FN alone: no vector table, no handlers
#     -s FN   every fault vector and every vector on Default_Handler must
#             call FN (the servo off) before anything else
#     -f N    exception frame per nested handler, default 108 (Cortex-M4F:
#             26 words with the FPU context, and the alignment word); 36
#             on a core without FPU (Cortex-M3: 8 words and the alignment)
#
# Prints a PASS or FAIL line per check (recursion, undeclared indirect
# calls, calls to unknown code, dynamic frames, frames it cannot read, the
# limit), the thread's and every handler's depth with its worst path, and
# last "worst case N of LIMIT bytes" ("at least N" when a check other than
# the limit failed: the figure is then incomplete). Exit status 0 when
# every check passes, 1 when one fails, 2 on bad usage or an unreadable
# image (a missing .su report included).
usage() {
    echo "usage: tools/stack-depth.sh [-l BYTES] [-i 'CALLER:TARGET ...'] [-t FUNCTION] [-s FUNCTION] [-f BYTES] ELF SU..." >&2
    exit 2
}
limit=
indirect=
thread=
servo_off=
frame=108
while getopts l:i:t:s:f: option; do
    case $option in
    l) limit=$OPTARG ;;
    i) indirect=$OPTARG ;;
    t) thread=$OPTARG ;;
    s) servo_off=$OPTARG ;;
    f) frame=$OPTARG ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || usage
elf=$1
shift
for number in "$limit" "$frame"; do
    case $number in *[!0-9]*) echo "stack-depth: not a byte count: $number" >&2; exit 2 ;; esac
done
if [ ! -f "$elf" ]; then
    echo "stack-depth: $elf: no such image" >&2
    exit 2
fi
engine=$(dirname "$0")/stack-depth.awk
tmp=$(mktemp -d "${TMPDIR:-/tmp}/stack-depth.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
trap 'exit 2' INT TERM

arm-none-eabi-nm -n --defined-only "$elf" >"$tmp/symbols" &&
    arm-none-eabi-objdump -d --no-show-raw-insn "$elf" >"$tmp/disasm" || {
    echo "stack-depth: $elf: cannot read the image (arm-none-eabi-nm, arm-none-eabi-objdump)" >&2
    exit 2
}
if [ -z "$limit" ]; then
    size=$(awk '$3 == "_stack_size" { print $1 }' "$tmp/symbols")
    if [ -z "$size" ]; then
        echo "stack-depth: $elf has no _stack_size symbol: give the stack with -l" >&2
        exit 2
    fi
    limit=$(printf '%d' "0x$size")
fi
if [ -z "$thread" ]; then
    arm-none-eabi-objcopy -O binary -j .isr_vector "$elf" "$tmp/vectors.bin" || exit 2
    od -An -tx4 -v "$tmp/vectors.bin" >"$tmp/vectors"
    if [ ! -s "$tmp/vectors" ]; then
        echo "stack-depth: $elf has no .isr_vector section: name the root with -t" >&2
        exit 2
    fi
fi
for su in "$@"; do
    if [ -d "$su" ]; then
        find "$su" -name '*.su' -exec cat {} +
    elif [ "${su%.map}" != "$su" ] && [ -f "$su" ]; then
        sed -n 's/^LOAD \(.*\)\.o$/\1.su/p' "$su" | while read -r object_su; do
            cat "$object_su" || exit 2
        done
    elif [ -f "$su" ]; then
        cat "$su"
    else
        echo "stack-depth: $su: no such .su file or directory" >&2
        exit 2
    fi
done >"$tmp/su" || {
    echo "stack-depth: a .su report is missing (objects are compiled with -fstack-usage)" >&2
    exit 2
}
if [ ! -s "$tmp/su" ]; then
    echo "stack-depth: no .su reports in: $* (compile with -fstack-usage)" >&2
    exit 2
fi

{
    echo "@options"
    echo "stack_size $limit"
    echo "exception_frame $frame"
    [ -n "$thread" ] && echo "thread $thread"
    [ -n "$servo_off" ] && echo "servo_off $servo_off"
    echo "@symbols"; cat "$tmp/symbols"
    echo "@su"; cat "$tmp/su"
    echo "@indirect"
    for pair in $indirect; do
        case $pair in
        ?*:?*) echo "${pair%%:*} ${pair#*:}" ;;
        *) echo "stack-depth: not CALLER:TARGET: $pair" >&2; exit 2 ;;
        esac
    done
    if [ -z "$thread" ]; then echo "@vectors"; cat "$tmp/vectors"; fi
    echo "@disasm"; cat "$tmp/disasm"
} >"$tmp/input" || exit 2
awk -f "$engine" "$tmp/input"
