# The tally and checks of the shell tests (source it): ok / bad count one
# check each, `check DESCRIPTION COMMAND...` runs the command as the check;
# the script ends with: echo "NAME: $pass/$total tests ok".
pass=0
total=0

ok() { pass=$((pass + 1)); total=$((total + 1)); }
bad() { total=$((total + 1)); echo "FAIL: $*"; }
check() { # description, then a command
    desc=$1; shift
    if "$@"; then ok; else bad "$desc"; fi
}

# The N-th value (default the first) of a number key in a JSON file written
# one object per line ("null" too), and of a string key.
json_num() { sed -n "s/.*\"$2\": *\([-+0-9.eEnul]*\).*/\1/p" "$1" | sed -n "${3:-1}p"; }
json_str() { sed -n "s/.*\"$2\": *\"\([^\"]*\)\".*/\1/p" "$1" | head -n 1; }
# |a - b| <= tol * |b|
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= t * m) }'; }
less() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && b != "" && a + 0 < b + 0) }'; }
