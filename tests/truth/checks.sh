# Sourced by the truth tools' tests: a scratch folder $work (removed on
# exit) and check DESCRIPTION COMMAND... adding to the tally $pass/$total.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
total=0
check() {
    desc=$1; shift
    total=$((total + 1))
    if "$@"; then pass=$((pass + 1)); else echo "FAIL: $desc"; fi
}
