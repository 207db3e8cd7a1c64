#!/bin/sh
# The command-line convention of every rollsim subcommand and the output
# faults of issue 13 (docs/faults.md), from the command line:
#   - a bad option: exit 2, "rollsim CMD: ..." on stderr; a missing input
#     file: exit 1, "rollsim CMD: FILE: ..."; --version, help [CMD]; an
#     unknown name answered with the valid ones; synth's model errors named
#     as simulate names them; the same log twice refused;
#   - outputs: a device stays a device, a FIFO's reader gets the bytes, a
#     link's target is replaced (the link stays), an existing file keeps its
#     mode, "-" is standard output; an output that is an input is refused
#     before anything is read; a set of files (trace, synth, demo) that
#     cannot be written whole leaves the old set;
#   - replaylog and fw_replay refuse counts beyond 32 bits.
# Uses $BUILD/rollsim, replaylog, fw_replay (BUILD=build/host or build/asan).
BUILD=${BUILD:-build/host}
R="$BUILD/rollsim"
T=$(mktemp -d /tmp/cli_faults.XXXXXX)
trap 'rm -rf "$T"' EXIT
passed=0
total=0
ok() { passed=$((passed + 1)); total=$((total + 1)); }
bad() { total=$((total + 1)); echo "cli_faults.sh: FAIL: $*" >&2; }

# expect STATUS FRAGMENT NAME -- command...: the exit status and the
# fragment in stderr.
expect() {
    want=$1; fragment=$2; name=$3; shift 4
    "$@" >"$T/stdout" 2>"$T/stderr"
    got=$?
    if [ "$got" -ne "$want" ]; then
        bad "$name: exit $got, expected $want: $(head -c 300 "$T/stderr")"
    elif ! grep -qF -- "$fragment" "$T/stderr"; then
        bad "$name: stderr lacks '$fragment': $(head -c 300 "$T/stderr")"
    else
        ok
    fi
}
same() { cmp -s "$1" "$2"; }

"$R" synth --preset poly5_ic1 --phi0 -1.12,1.02,-0.7 --out-prefix "$T/run" >/dev/null 2>&1 || bad "synth"
printf 'not a capture\n' >"$T/garbage.bin"

# --- one convention: bad option 2, missing file 1, the message's form ------
for cmd in simulate demo decode identify trace synth compare console; do
    expect 2 "rollsim $cmd: " "$cmd --no-such-option" -- "$R" "$cmd" --no-such-option
done
expect 1 "rollsim simulate: $T/missing.txt: cannot open" "simulate, missing params" -- \
    "$R" simulate --params "$T/missing.txt" --phi0 0
expect 1 "rollsim simulate: $T/missing.csv: cannot open" "simulate, missing input" -- \
    "$R" simulate --preset poly5_ic1 --input "$T/missing.csv"
expect 1 "rollsim decode: $T/missing.bin: " "decode, missing input" -- \
    "$R" decode "$T/missing.bin" --out "$T/d.csv"
expect 1 "rollsim identify: $T/missing.csv: cannot open" "identify, missing log" -- \
    "$R" identify --log "$T/missing.csv" --out "$T/p.txt"
expect 1 "rollsim trace: $T/missing.csv: cannot open" "trace, missing log" -- \
    "$R" trace --log "$T/missing.csv" --holdout "$T/run3.csv" --out "$T/tr"
expect 1 "rollsim synth: $T/missing.txt: cannot open" "synth, missing params" -- \
    "$R" synth --params "$T/missing.txt" --phi0 0 --out-prefix "$T/s"
expect 1 "rollsim compare: $T/missing.txt: cannot open" "compare, missing params" -- \
    "$R" compare --params "$T/missing.txt" --log "$T/run1.csv" --out "$T/cmp"
expect 1 "rollsim console: $T/missing-tty: cannot open" "console, missing device" -- \
    "$R" console "$T/missing-tty"
expect 1 "rollsim console: $T/missing.txt: cannot open" "console, missing script" -- \
    "$R" console /dev/null --script "$T/missing.txt"
expect 1 "rollsim console: $T/garbage.bin: not a serial device" "console, not a terminal" -- \
    "$R" console "$T/garbage.bin" </dev/null
expect 1 "rollsim compare: $T/missing.csv: cannot open" "compare, missing log" -- \
    "$R" compare --params tests/data/poly5_ic2.params --log "$T/missing.csv" --out "$T/cmp"
expect 1 "rollsim demo: $T/garbage.bin/out" "demo, a file where its directory should be" -- \
    "$R" demo --out "$T/garbage.bin/out"
expect 2 "--dt '0' must be a positive number" "simulate --dt 0" -- \
    "$R" simulate --preset poly5_ic1 --phi0 0 --dt 0
expect 2 "--t-end '-1' must be a positive number" "simulate --t-end -1" -- \
    "$R" simulate --preset poly5_ic1 --phi0 0 --t-end -1

"$R" --version >"$T/stdout" 2>&1 && grep -q '^rollsim [0-9]' "$T/stdout" && ok || bad "--version"
"$R" help >"$T/stdout" 2>&1 && grep -q 'identify' "$T/stdout" && ok || bad "help"
"$R" help synth >"$T/stdout" 2>&1 && grep -q 'out-prefix' "$T/stdout" && ok || bad "help synth"
expect 2 "(simulate, demo, decode, identify, trace, synth, compare, console, help)" "unknown command" -- "$R" frobnicate
expect 2 "(simulate, demo, decode, identify, trace, synth, compare, console, help)" "help unknown" -- "$R" help frobnicate

# unknown names list the valid ones
expect 2 "(coulomb_friction, stick_slip_friction, quadratic_damping" "synth --effect unknown" -- \
    "$R" synth --preset poly5_ic1 --phi0 0 --out-prefix "$T/s" --effect magic=1
expect 2 "coulomb_friction, quadratic_damping" "trace --candidates unknown" -- \
    "$R" trace --log "$T/run1.csv" --holdout "$T/run3.csv" --out "$T/tr" --candidates magic
expect 2 "linear_ic1, linear_ic2, poly5_ic1, poly5_ic2" "synth --preset unknown" -- \
    "$R" synth --preset nope --phi0 0 --out-prefix "$T/s"
expect 2 "(--preset, --params, --phi0" "simulate unknown option lists the options" -- \
    "$R" simulate --phi1 0
# synth names the model's error as simulate does (on main: "model error -10")
expect 2 "MODEL_EEFFECT" "synth, a non-physical effect" -- \
    "$R" synth --preset poly5_ic1 --phi0 0 --out-prefix "$T/s" --effect coulomb_friction=-0.05
# the same log twice
expect 2 "is the same file as" "identify, one log twice" -- \
    "$R" identify --log "$T/run1.csv" --log "$T/run1.csv" --out "$T/p.txt"
ln -s run1.csv "$T/alias.csv"
expect 2 "is the same file as" "trace, one log as fit and held-out run" -- \
    "$R" trace --log "$T/run1.csv" --holdout "$T/alias.csv" --out "$T/tr"

# --- an output that is an input: refused, the input intact ----------------
cp "$T/run1.csv" "$T/keep.csv"
expect 2 "is the same file as the input" "simulate --input X --out X" -- \
    "$R" simulate --preset poly5_ic1 --input "$T/run1.csv" --out "$T/run1.csv"
same "$T/run1.csv" "$T/keep.csv" && ok || bad "simulate --input X --out X changed X"
expect 2 "is the same file as the input" "simulate --input X --out LINK-TO-X" -- \
    "$R" simulate --preset poly5_ic1 --input "$T/run1.csv" --out "$T/alias.csv"
same "$T/run1.csv" "$T/keep.csv" && ok || bad "simulate through a link changed X"
expect 2 "is the same file as the output" "simulate --svg X --out X" -- \
    "$R" simulate --preset poly5_ic1 --phi0 -1 --out "$T/both" --svg "$T/both"
[ ! -e "$T/both" ] && ok || bad "simulate --svg X --out X wrote X"
expect 2 "is the same file as the input" "identify --log X --out X" -- \
    "$R" identify --log "$T/run1.csv" --out "$T/run1.csv"
same "$T/run1.csv" "$T/keep.csv" && ok || bad "identify --log X --out X changed X"

# --- the node at --out ------------------------------------------------------
sim() { "$R" simulate --preset poly5_ic1 --phi0 -1.12 --t-end 0.1 "$@"; }
sim --out "$T/ref.csv" 2>/dev/null
if mknod "$T/null" c 1 3 2>/dev/null; then
    sim --out "$T/null" 2>"$T/stderr" && [ -c "$T/null" ] && ok || bad "a character device became $(ls -l "$T/null")"
else
    sim --out /dev/null 2>"$T/stderr" && [ -c /dev/null ] && ok || bad "--out /dev/null"
fi
mkfifo "$T/fifo"
# (a writer that replaced the FIFO by a file would leave the reader waiting)
timeout 20 cat "$T/fifo" >"$T/from_fifo" &
reader=$!
sim --out "$T/fifo" 2>"$T/stderr"
status=$?
wait "$reader"
[ "$status" -eq 0 ] && [ -p "$T/fifo" ] && same "$T/from_fifo" "$T/ref.csv" && ok ||
    bad "FIFO: status $status, reader got $(wc -c <"$T/from_fifo") bytes"
mkdir "$T/elsewhere"
printf 'old\n' >"$T/elsewhere/target.csv"
ln -s elsewhere/target.csv "$T/link.csv"
sim --out "$T/link.csv" 2>"$T/stderr"
[ -L "$T/link.csv" ] && same "$T/elsewhere/target.csv" "$T/ref.csv" && ok ||
    bad "symlink: link replaced or target not written"
printf 'private\n' >"$T/private.csv"
chmod 600 "$T/private.csv"
sim --out "$T/private.csv" 2>"$T/stderr"
[ "$(stat -c %a "$T/private.csv")" = 600 ] && same "$T/private.csv" "$T/ref.csv" && ok ||
    bad "mode 0600 became $(stat -c %a "$T/private.csv")"
sim --out - >"$T/stdout.csv" 2>"$T/stderr" && same "$T/stdout.csv" "$T/ref.csv" && ok ||
    bad "simulate --out -"
"$R" identify --log "$T/run1.csv" --log "$T/run2.csv" --out - --no-refine >"$T/params_stdout" \
    2>"$T/stderr" && grep -q '^T_s = ' "$T/params_stdout" && ! grep -q '^|' "$T/params_stdout" &&
    ok || bad "identify --out -: $(head -c 200 "$T/stderr")"
cp "$T/params_stdout" "$T/p1.csv"
expect 2 "is the same file as the input" "synth --params X --out-prefix writing X" -- \
    "$R" synth --params "$T/p1.csv" --phi0 0 --out-prefix "$T/p"
same "$T/p1.csv" "$T/params_stdout" && ok || bad "synth overwrote its --params"

# --- sets of files: a failure leaves the old set ------------------------------
# A full disk is a file-size limit (writes past it fail with EFBIG, as with
# ENOSPC): a limit the small files pass and the large ones do not.
limited() { # BLOCKS(512 bytes) command...
    blocks=$1; shift
    (trap '' XFSZ; ulimit -f "$blocks" && "$@")
}
mkdir "$T/tr"
for f in params_before.txt params_after.txt report.md summary.json; do
    printf 'old %s\n' "$f" >"$T/tr/$f"
done
limited 16 "$R" trace --log "$T/run1.csv" --log "$T/run2.csv" --holdout "$T/run3.csv" \
    --out "$T/tr" >/dev/null 2>"$T/stderr"
status=$?
old=0
for f in params_before.txt params_after.txt report.md summary.json; do
    grep -q "^old $f\$" "$T/tr/$f" && old=$((old + 1))
done
[ "$status" -eq 1 ] && [ "$old" -eq 4 ] && grep -q "rollsim trace: $T/tr" "$T/stderr" &&
    [ "$(ls -A "$T/tr" | wc -l)" -eq 4 ] && ok ||
    bad "trace on a full disk: status $status, $old of 4 old files left, stderr '$(head -c 200 "$T/stderr")', $(ls -A "$T/tr" | tr '\n' ' ')"
"$R" trace --log "$T/run1.csv" --log "$T/run2.csv" --holdout "$T/run3.csv" --out "$T/tr" \
    >/dev/null 2>&1 && ! grep -q '^old' "$T/tr/report.md" && [ -f "$T/tr/run1.svg" ] && ok ||
    bad "trace without the limit did not replace the set"
grep -Eq '^T_s = [0-9]\.[0-9]{1,6}$' "$T/tr/params_after.txt" && ok ||
    bad "params_after.txt: $(grep '^T_s' "$T/tr/params_after.txt")"

# synth: the release from 0 rad logs small counts, the one from -1.12 rad
# long ones: a limit between their sizes lets the first through only.
"$R" synth --preset poly5_ic1 --phi0 0,-1.12 --out-prefix "$T/size" >/dev/null 2>&1
small=$(wc -c <"$T/size1.csv")
large=$(wc -c <"$T/size2.csv")
printf 'old log 1\n' >"$T/set1.csv"
printf 'old log 2\n' >"$T/set2.csv"
limited $(((small + large) / 2 / 512)) "$R" synth --preset poly5_ic1 --phi0 0,-1.12 \
    --out-prefix "$T/set" >/dev/null 2>"$T/stderr"
status=$?
[ "$status" -eq 1 ] && grep -q '^old log 1$' "$T/set1.csv" && grep -q '^old log 2$' "$T/set2.csv" &&
    grep -q 'rollsim synth: ' "$T/stderr" && ok ||
    bad "synth on a full disk ($small < limit < $large): status $status, set1: $(head -c 20 "$T/set1.csv")"
[ -z "$(find "$T" -maxdepth 2 -name '*.tmp-*' -o -maxdepth 2 -name '.rollsim-set-*')" ] && ok ||
    bad "temporaries left: $(find "$T" -name '*tmp-*' -o -name '.rollsim-set-*')"

# demo: into an existing directory, a user's file there stays
mkdir "$T/demo"
printf 'mine\n' >"$T/demo/notes.txt"
printf 'old report\n' >"$T/demo/report.md"
limited 64 "$R" demo --out "$T/demo" >/dev/null 2>"$T/stderr"
status=$?
[ "$status" -eq 1 ] && grep -q '^old report$' "$T/demo/report.md" && [ ! -e "$T/demo/ic1.csv" ] && ok ||
    bad "demo on a full disk: status $status, report '$(head -c 20 "$T/demo/report.md")'"
"$R" demo --out "$T/demo" >/dev/null 2>&1 && grep -q '^mine$' "$T/demo/notes.txt" &&
    ! grep -q '^old' "$T/demo/report.md" && ok || bad "demo into an existing directory"

# --- replaylog and fw_replay: counts beyond 32 bits --------------------------
printf '# rollrig-log 1\n# sample_hz=1000\nt_s,phi_rad,u_Nm\n0,0,0\n0.001,1e30,0\n' >"$T/huge.csv"
expect 1 "sample 2 (t = 0.001 s): angle 1e+30 rad" "replaylog --from-log beyond int32" -- \
    "$BUILD/replaylog" "$T/r.rrpl" --from-log "$T/huge.csv"
[ ! -e "$T/r.rrpl" ] && ok || bad "replaylog wrote its output"
expect 1 "sample 2 (t = 0.001 s): angle 1e+30 rad" "fw_replay beyond int32" -- \
    "$BUILD/fw_replay" "$T/huge.csv" "$T/r.bin"
printf '# rollrig-log 1\n# sample_hz=1000\nt_s,phi_rad,u_Nm\n0,0,0\n0.001,20,0\n' >"$T/jump.csv"
expect 1 "more than the 16-bit encoder counter can follow" "fw_replay, a step too large" -- \
    "$BUILD/fw_replay" "$T/jump.csv" "$T/r.bin"

echo "cli_faults.sh: $passed/$total tests ok"
[ "$passed" -eq "$total" ]
