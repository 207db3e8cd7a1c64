#!/bin/sh
# Static analysis gate: cppcheck over every C source of the project, with
# warnings as errors. A finding is fixed, or suppressed inline with
# "cppcheck-suppress <id>" and a comment on the same or previous line saying
# why the code is right. One test per top-level source folder, so that the
# tally says where the findings are.
#
# tests/cppcheck_pending.txt lists "file id" pairs found in code that
# another branch still owns at the time of writing: they are printed, not
# counted, and the list is meant to be empty on main.
dirs="model firmware hal host-sim tests"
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
    -Imodel -Ihal -Ifirmware -Ihost-sim -Itests $present 2>&1)
pending_list=$(dirname "$0")/cppcheck_pending.txt
is_pending() { # finding line
    f=${1%%:*}
    id=$(printf '%s\n' "$1" | sed -n 's/.*\[\([A-Za-z0-9_]*\)\]$/\1/p')
    grep -v '^#' "$pending_list" 2>/dev/null | grep -qx "$f $id"
}
pending=""
fresh=""
while IFS= read -r line; do
    [ -n "$line" ] || continue
    if is_pending "$line"; then pending="$pending$line
"; else fresh="$fresh$line
"; fi
done <<EOT
$findings
EOT
findings=$fresh
if [ -n "$pending" ]; then
    echo "pending in code owned by another branch (tests/cppcheck_pending.txt), not counted:"
    printf '%s' "$pending" | sed 's/^/    /'
fi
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
