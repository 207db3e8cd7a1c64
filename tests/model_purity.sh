#!/bin/sh
# model/ must stay pure: no heap or I/O, no global or static mutable
# variable, no header outside the C standard library and the project, no
# variable-length array.
BUILD=${BUILD:-build/host}
passed=0
failed=0
report() { # name, offending lines (empty: pass)
    if [ -z "$2" ]; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "$1:"
        printf '%s\n' "$2" | sed 's/^/    /'
    fi
}
set -- "$BUILD"/obj/model/*.o "$BUILD"/obj/model/fixed/*.o
if [ ! -f "$1" ]; then
    echo "no objects under $BUILD/obj/model"
    echo "model_purity: 0/1 tests ok"
    exit 1
fi
report "heap or I/O calls in model/" \
    "$(nm -u "$@" | grep -E ' U (malloc|calloc|realloc|free|printf|fprintf|puts|fopen|exit|abort)$')"
# Objects in writable sections (.data.rel.ro is read-only after relocation).
# Sanitizer builds add writable bookkeeping of their own: plain build only.
if [ "$BUILD" = build/host ]; then
    report "mutable globals or statics in model/" "$(objdump -t "$@" |
        grep -E '[[:space:]](\.data|\.bss|\.data\.rel|\.data\.rel\.local|\*COM\*)[[:space:]]' |
        grep -vE '[[:space:]]\.(data|bss)[[:space:]]+0+[[:space:]]+\.(data|bss)$')"
fi
std='assert|complex|ctype|errno|fenv|float|inttypes|iso646|limits|locale|math|setjmp|signal|stdalign|stdarg|stdatomic|stdbool|stddef|stdint|stdio|stdlib|stdnoreturn|string|tgmath|threads|time|uchar|wchar|wctype'
report "non-standard system headers in model/" \
    "$(grep -nE '^#include <' model/*.c model/*.h model/fixed/*.c model/fixed/*.h | grep -vE "<($std)\\.h>")"
vla=""
for f in model/*.c model/fixed/*.c; do
    vla="$vla$(gcc -std=c11 -Wvla -fsyntax-only -Imodel -Imodel/fixed "$f" 2>&1)"
done
report "variable-length arrays in model/" "$vla"
echo "model_purity: $passed/$((passed + failed)) tests ok"
[ "$failed" -eq 0 ]
