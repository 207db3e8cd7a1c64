#!/bin/sh
# The layers the build enforces (the Makefile's INCLUDES_*, cross_compile):
# each layer's sources compile with only the include paths of that layer,
# and a header of a layer it may not use does not compile there.
#  - every host-built source compiles (-fsyntax-only) with the paths
#    `make print-includes` gives it: the paths are enough;
#  - from each layer a probe includes one header of every layer, and
#    exactly the allowed ones compile (the rule, written here: model sees
#    only itself; firmware model, hal and the codecs; host-sim model, the
#    codecs and itself; the independent truth nothing but the harness);
#  - in a board image (with arm-none-eabi-gcc) the chip's and the board's
#    headers reach hal/ and no firmware or model source.
MAKE=${MAKE:-make}
passed=0
total=0
result() { # STATUS DESCRIPTION: STATUS 0 passes
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "  FAIL: $2"; fi
}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/layers.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
# The paths of every place asked below, from one make run (it reads the
# whole Makefile): lines "BOARD PATH: FLAGS", BOARD - for the host.
boards=$(cd boards && ls)
# The host-built folders (each source compiled below), and the layers.
dirs="model model/fixed firmware/codec firmware firmware/fixed hal/host host-sim host-sim/ident
    tools bench tests/truth"
layers="model firmware/codec hal firmware host-sim tools bench tests tests/truth"
srcs=$(for d in $dirs $layers; do printf '%s/probe.c ' "$d"; done)
{
    "$MAKE" --no-print-directory -s print-includes SRC="$srcs" | sed 's/^/- /'
    for board in $boards; do
        "$MAKE" --no-print-directory -s print-includes SRC="firmware/probe.c model/probe.c hal/stm32f4/probe.c" \
            BOARD=$board | sed "s/^/$board /"
    done
} >"$tmp/paths" || { echo "layers: make print-includes failed"; echo "layers: 0/1 tests ok"; exit 1; }
includes() { # PATH [BOARD]: its flags; status 1 when none were printed
    awk -v b="${2:--}" -v p="$1:" '$1 == b && $2 == p { $1 = ""; $2 = ""; print; found = 1 }
        END { exit !found }' "$tmp/paths"
}

# --- every source with its own layer's paths
for dir in $dirs; do
    flags=$(includes "$dir/probe.c") || { result 1 "$dir: no include paths"; continue; }
    # shellcheck disable=SC2086
    gcc -std=c11 -fsyntax-only $flags "$dir"/*.c >"$tmp/out" 2>&1
    status=$?
    [ $status -ne 0 ] && sed 's/^/    /' "$tmp/out" | head -n 5
    result $status "$dir: does not compile with only $flags"
done

# --- one header of each layer, from each layer: LAYER ALLOWED...
headers="model:model.h codec:telemetry.h hal:hal.h firmware:app.h host-sim:riglog.h tests:harness.h"
probe() { # SOURCE-PATH HEADER [BOARD]: 0 when it compiles there
    flags=$(includes "$1" "$3") || return 2
    printf '#include "%s"\n' "$2" >"$tmp/probe.c"
    # shellcheck disable=SC2086
    ${3:+arm-none-eabi-}gcc -std=c11 -fsyntax-only $flags "$tmp/probe.c" >/dev/null 2>&1
}
while read -r layer allowed; do
    for pair in $headers; do
        name=${pair%%:*}
        header=${pair#*:}
        case " $allowed " in
        *" $name "*) expect=0 ;;
        *) expect=1 ;;
        esac
        probe "$layer/probe.c" "$header"
        status=$?
        [ $status -eq 2 ] && { result 1 "$layer: no include paths"; continue; }
        [ $status -eq $expect ]
        ok=$?
        if [ $expect -eq 0 ]; then
            result $ok "$layer may include $header ($name) but it does not compile"
        else
            result $ok "$layer must not reach $header ($name), and it compiles"
        fi
    done
done <<'RULES'
model model
firmware/codec codec
hal hal
firmware model codec hal firmware
host-sim model codec host-sim
tools model codec hal firmware host-sim
bench model
tests model codec hal firmware host-sim tests
tests/truth tests
RULES

# --- the board image: chip and board headers in hal/ only
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    for board in $boards; do
        probe hal/stm32f4/probe.c board.h $board
        result $? "$board: hal/stm32f4 cannot include its board.h"
        for layer in firmware model; do
            for header in board.h regs_core.h chip.h; do
                probe $layer/probe.c $header $board
                [ $? -eq 1 ]
                result $? "$board: $layer reaches the chip's $header"
            done
        done
    done
else
    echo "layers: arm-none-eabi-gcc not installed: the board images' paths not checked"
fi
echo "layers: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
