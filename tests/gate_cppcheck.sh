#!/bin/sh
# Static analysis gate: cppcheck over every C source of the project, with
# warnings as errors. A finding is fixed, or suppressed inline with
# "cppcheck-suppress <id>" and a comment on the same or previous line saying
# why the code is right. One test per top-level source folder, so that the
# tally says where the findings are. CHIP_FLAGS: the default board's
# include paths and defines (its board.mk, via tests/gates.mk), so that
# the drivers are read with their registers' types.

dirs="model firmware hal boards host-sim tools tests"
if ! command -v cppcheck >/dev/null 2>&1; then
    echo "cppcheck not installed (Debian package cppcheck)"
    echo "gate_cppcheck: 0/1 tests ok"
    exit 1
fi
present=""
for d in $dirs; do [ -d "$d" ] && present="$present $d"; done
# shellcheck disable=SC2086
findings=$(cppcheck --std=c11 --enable=warning,style,performance,portability \
    --inline-suppr --error-exitcode=0 -q \
    --template='{file}:{line}:{column}: {severity}: {message} [{id}]' \
    -Imodel -Ihal -Ifirmware -Ifirmware/codec -Ihost-sim -Itests $CHIP_FLAGS $present 2>&1)
passed=0
total=0
for d in $present; do
    total=$((total + 1))
    mine=$(printf '%s\n' "$findings" | grep -E "^$d/" )
    if [ -z "$mine" ]; then
        passed=$((passed + 1))
    else
        echo "cppcheck findings in $d/:"
        printf '%s\n' "$mine" | sed 's/^/    /'
    fi
done
# Anything cppcheck said that names no project file (a crash, a bad option).
other=$(printf '%s\n' "$findings" | grep -v '^$' | grep -vE "^($(echo $present | tr ' ' '|'))/")
total=$((total + 1))
if [ -z "$other" ]; then
    passed=$((passed + 1))
else
    echo "cppcheck reported outside the sources:"
    printf '%s\n' "$other" | sed 's/^/    /'
fi
echo "gate_cppcheck: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
