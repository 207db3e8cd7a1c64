#!/bin/sh
# Run every test program given on the command line, add up their tallies
# ("NAME: P/T tests ok"), and end with the one line "N passed, M failed".
# A program that crashes or prints no tally counts as one failed test.
# An argument may be a command line with words ("env BUILD=... tests/x.sh").
passed=0
failed=0
for prog in "$@"; do
    out=$(eval "timeout 900 $prog" 2>&1)
    status=$?
    printf '%s\n' "$out" | grep -v ' tests ok$' | sed 's/^/  /'
    tally=$(printf '%s\n' "$out" | sed -n 's/^.*: \([0-9]*\)\/\([0-9]*\) tests ok$/\1 \2/p' | tail -n 1)
    if [ -z "$tally" ]; then
        echo "$prog: no tally (exit status $status)"
        failed=$((failed + 1))
        continue
    fi
    ok=${tally% *}
    total=${tally#* }
    bad=$((total - ok))
    [ "$status" -ne 0 ] && [ "$bad" -eq 0 ] && bad=1
    echo "$prog: $ok/$total tests ok"
    passed=$((passed + ok))
    failed=$((failed + bad))
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
