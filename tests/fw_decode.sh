#!/bin/sh
# fw_replay and rollsim decode end to end: a model-made rig log through the
# control application on the host, its telemetry decoded back into a rig
# log; then the decoder on damaged streams (garbage, a flipped byte, a
# repeated frame, a cut end) and on bad input.
BUILD=${BUILD:-build/host}
ROLLSIM=$BUILD/rollsim
REPLAY=$BUILD/fw_replay
work=$(mktemp -d "${TMPDIR:-/tmp}/fw_decode.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM

passed=0
total=0
result() { # result STATUS DESCRIPTION
    total=$((total + 1))
    if [ "$1" -eq 0 ]; then passed=$((passed + 1)); else echo "  FAIL: $2"; fi
}
rows() { grep -v '^#' "$1" | sed 1d | wc -l; }
# Rows of OUT.csv, or of the numbered logs OUT-1.csv ... a broken time base
# cut it into (each a rig log of its own).
rows_all() {
    if [ -e "$1" ]; then rows "$1"; return; fi
    total_rows=0
    for part in "${1%.csv}"-*.csv; do
        [ -e "$part" ] && total_rows=$((total_rows + $(rows "$part")))
    done
    echo "$total_rows"
}

# A 3 s release of poly5_ic1 from -1.12 rad, as a rig log.
"$ROLLSIM" simulate --preset poly5_ic1 --phi0 -1.12 --t-end 3 --out "$work/sim.csv"
{ printf '# rollrig-log 1\n# sample_hz=1000\n'; cat "$work/sim.csv"; } >"$work/log.csv"
printf '# t_s command\n0.5 status\n2.9 counters\n' >"$work/cmds.txt"

"$REPLAY" "$work/log.csv" "$work/tlm.bin" --hold 0.3 --commands "$work/cmds.txt"
result $? "fw_replay runs the log (0.3 s held at rest first)"

"$ROLLSIM" decode "$work/tlm.bin" --out "$work/dec.csv" --replies >"$work/replies.txt" 2>"$work/err.txt"
result $? "decode of a clean stream exits 0"
[ "$(rows "$work/dec.csv")" -eq 3301 ]
result $? "one row per tick: 300 held + 3001 logged"
grep -q '^# rollrig-log 1$' "$work/dec.csv" && grep -q '^# sample_hz=1000$' "$work/dec.csv" &&
    grep -q '^# encoder_cpr=16384$' "$work/dec.csv" &&
    grep -q '^t_s,enc_counts,u_Nm,tick,seq,servo_mode,phi_meas_rad,rate_radps,x1,x2,phi_pred_rad,xvb_r,xvb_l,cl,innovation_rad,lookahead_rad,lookahead_err_rad,flags$' "$work/dec.csv"
result $? "rig-log metadata and header"
grep -q '^reply 0: ok status mode=off' "$work/replies.txt" &&
    grep -q '^reply 1: ok counters ticks=3200 ' "$work/replies.txt"
result $? "the command replies are in the stream, in order"
grep -q '0 dropped, 0 duplicated, 0 CRC failures, 0 resyncs' "$work/err.txt"
result $? "decode reports a clean stream"

# The CSV is a rig log the host tools read (rollsim simulate --input uses
# the same reader as identify and trace).
"$ROLLSIM" simulate --preset poly5_ic1 --input "$work/dec.csv" --out "$work/resim.csv" 2>"$work/resim.err"
result $? "the decoded CSV reads back as a rig log"

# The release is flagged once (flags bit 1) and the shadow follows the log:
# |innovation| within the 4e-3 rad of tests/test_fw_predictor.c.
awk -F, '!/^#/ && NR > 6 { if (int($18 / 2) % 2 == 1) releases++;
    v = $15 + 0; if (v < 0) v = -v; if (v > worst) worst = v }
    END { exit !(releases == 1 && worst <= 4e-3) }' "$work/dec.csv"
result $? "one release, and the shadow's innovation within 4e-3 rad"

# --from-release: the run identify and trace expect, t_s = 0 at the last
# still frame before the release, every encoder count that of the original
# log (its phi_rad rounded to counts, as fw_replay fed them).
"$ROLLSIM" decode "$work/tlm.bin" --out "$work/run.csv" --from-release 2>/dev/null
result $? "decode --from-release exits 0"
grep -v '^#' "$work/run.csv" | sed 1d | cut -d, -f1,2 >"$work/run_counts.txt"
sed 1d "$work/sim.csv" | awk -F, '{ c = $2 * 16384 / 6.283185307179586;
    printf "%s,%d\n", $1, (c < 0 ? -int(-c + 0.5) : int(c + 0.5)) }' >"$work/sim_counts.txt"
cmp -s "$work/run_counts.txt" "$work/sim_counts.txt"
result $? "--from-release: 3001 rows, t_s from 0, the original log's counts"
"$REPLAY" "$work/log.csv" "$work/norelease.bin" 2>/dev/null
"$ROLLSIM" decode "$work/norelease.bin" --out "$work/norelease.csv" --from-release 2>"$work/nr.err"
[ $? -eq 1 ] && [ ! -e "$work/norelease.csv" ] && grep -q 'no release' "$work/nr.err"
result $? "--from-release without a release (log not held first): exit 1, no output"

# Garbage between frames: 300 bytes mid-frame, at the first offset from
# 100000 on between two non-zero bytes (wherever the replies' lengths put
# the frame boundaries).
at=$(od -An -v -tu1 -j 99999 -N 100 "$work/tlm.bin" |
    awk '{ for (i = 1; i <= NF; ++i) b[n++] = $i }
         END { for (i = 1; i < n; ++i) if (b[i - 1] && b[i]) { print 99999 + i; exit } }')
head -c "$at" "$work/tlm.bin" >"$work/garbage.bin"
head -c 300 /dev/urandom >>"$work/garbage.bin"
tail -c +$((at + 1)) "$work/tlm.bin" >>"$work/garbage.bin"
"$ROLLSIM" decode "$work/garbage.bin" --out "$work/garbage.csv" 2>"$work/garbage.err"
status=$?
n=$(rows_all "$work/garbage.csv")
[ $status -eq 1 ] && [ "$n" -ge 3295 ] && [ "$n" -le 3300 ] && grep -q 'resynchronised' "$work/garbage.err"
result $? "garbage: exit 1, resynchronised, the rest of the stream kept ($n rows)"

# One data byte changed inside a frame: a CRC failure, that frame dropped.
# A COBS code byte of a 72-byte payload is at most 0x49, so the first byte
# above that from offset 5000 on is data; it is changed to another such.
at=$(od -A d -t u1 -v -j 5000 -N 200 "$work/tlm.bin" |
    awk '{ for (i = 2; i <= NF; ++i) if ($i > 73 && $i < 255) { print $1 + i - 2, $i; exit } }')
offset=${at% *}
value=${at#* }
cp "$work/tlm.bin" "$work/flip.bin"
printf "$(printf '\\%03o' $((value + 1)))" | dd of="$work/flip.bin" bs=1 seek="$offset" conv=notrunc 2>/dev/null
"$ROLLSIM" decode "$work/flip.bin" --out "$work/flip.csv" 2>"$work/flip.err"
status=$?
[ $status -eq 1 ] && grep -q ', 1 dropped, 0 duplicated, 1 CRC failures, 1 resyncs' "$work/flip.err" &&
    grep -q 'cut into 2 logs' "$work/flip.err" && [ ! -e "$work/flip.csv" ] &&
    [ "$(rows_all "$work/flip.csv")" -eq 3300 ] &&
    "$ROLLSIM" simulate --preset poly5_ic1 --input "$work/flip-2.csv" --out /dev/null 2>/dev/null
result $? "a flipped byte: one CRC failure, one frame dropped, cut there into two logs that read back, exit 1"

# A frame sent twice (the first 75 bytes are frame 0): counted, written once.
head -c 75 "$work/tlm.bin" >"$work/frame0.bin"
{ cat "$work/tlm.bin" "$work/frame0.bin"; } >"$work/dup.bin"
"$ROLLSIM" decode "$work/dup.bin" --out "$work/dup.csv" 2>"$work/dup.err"
[ $? -eq 1 ] && grep -q ', 0 dropped, 1 duplicated,' "$work/dup.err" && [ "$(rows "$work/dup.csv")" -eq 3301 ]
result $? "a repeated frame: counted as duplicated, written once"

# A capture cut mid-frame.
size=$(wc -c <"$work/tlm.bin")
head -c $((size - 30)) "$work/tlm.bin" >"$work/cut.bin"
"$ROLLSIM" decode "$work/cut.bin" --out "$work/cut.csv" 2>"$work/cut.err"
[ $? -eq 1 ] && grep -q 'ends inside a frame' "$work/cut.err" && [ "$(rows "$work/cut.csv")" -eq 3300 ]
result $? "a cut end: reported, the complete frames kept"

# Bad input: nothing written, exit 1 (2 is for a bad command line).
"$ROLLSIM" decode "$work/none.bin" --out "$work/none.csv" 2>/dev/null
[ $? -eq 1 ] && [ ! -e "$work/none.csv" ]
result $? "a missing input: exit 1, no output"
head -c 5000 /dev/urandom | tr -d '\000' >"$work/noise.bin"
"$ROLLSIM" decode "$work/noise.bin" --out "$work/noise.csv" 2>"$work/noise.err"
[ $? -eq 1 ] && [ ! -e "$work/noise.csv" ] && grep -q 'no telemetry frame' "$work/noise.err"
result $? "noise only: exit 1, no output"
"$ROLLSIM" decode "$work/tlm.bin" --out "$work/no/such/dir.csv" 2>/dev/null
[ $? -eq 1 ]
result $? "an unwritable output: exit 1"
"$ROLLSIM" decode "$work/tlm.bin" 2>/dev/null
[ $? -eq 2 ]
result $? "no --out: usage, exit 2"
"$REPLAY" "$work/sim.csv" "$work/x.bin" 2>"$work/replay.err"
[ $? -eq 1 ] && [ ! -e "$work/x.bin" ] && grep -q 'not a rig log' "$work/replay.err"
result $? "fw_replay refuses a file that is not a rig log"
printf '1.0 status\n0.5 status\n' >"$work/badcmds.txt"
"$REPLAY" "$work/log.csv" "$work/x.bin" --commands "$work/badcmds.txt" 2>"$work/replay.err"
[ $? -eq 1 ] && grep -q 'badcmds.txt:2:' "$work/replay.err"
result $? "fw_replay refuses commands out of time order, with file and line"

echo "fw_decode: $passed/$total tests ok"
[ $passed -eq $total ]
