#!/bin/sh
# The firmware logic tests (plain host build) once under valgrind: reads of
# uninitialised memory and leaks that ASan does not see. Arguments: the test
# binaries. Each binary is one test; it passes when valgrind finds nothing
# and the binary's own tally is clean.
if [ $# -eq 0 ]; then
    echo "notice: no firmware logic tests (test_fw_*) in this tree yet; valgrind gate skipped"
    echo "gate_valgrind: 0/0 tests ok"
    exit 0
fi
if ! command -v valgrind >/dev/null 2>&1; then
    echo "valgrind not installed (Debian package valgrind)"
    echo "gate_valgrind: 0/$# tests ok"
    exit 1
fi
passed=0
for bin in "$@"; do
    out=$(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
        --track-origins=yes "$bin" 2>&1)
    status=$?
    if [ "$status" -eq 0 ]; then
        passed=$((passed + 1))
    else
        echo "$bin under valgrind (exit status $status):"
        printf '%s\n' "$out" | grep -v ' tests ok$' | sed 's/^/    /' | head -60
    fi
done
echo "gate_valgrind: $passed/$# tests ok"
[ "$passed" -eq $# ]
