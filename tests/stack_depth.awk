# Worst-case stack depth of a Cortex-M image, from its disassembly and
# GCC's -fstack-usage reports (tests/gate_stack.sh runs it).
#
# Input files, in this order, each announced by a "@section" line that the
# driver script writes in front of it:
#   @symbols   nm -n --defined-only: "address type name"
#   @su        the .su files: "file:line:col:name<TAB>bytes<TAB>kind"
#   @indirect  tests/stack_indirect.txt: "caller target..." ('#' comments)
#   @vectors   od -An -tx4 of the .isr_vector section: the table words
#   @disasm    objdump -d --no-show-raw-insn
#   @limits    "stack_size BYTES", "servo_off FUNCTION"
#
# A function's frame is its .su figure; a library function, which has no
# .su, is read from its code (push, vpush, sub sp, pre-decrementing stores). Calls are bl/blx
# and branches to another function's first instruction (tail calls); an
# indirect call (blx rN, bx rN) must be resolved by the @indirect file.
# Exception handlers nest: the worst case is the thread-mode depth from
# Reset_Handler plus, for every distinct handler in the vector table, its
# own depth and the hardware's exception frame (26 words with the FPU
# context, plus 4 bytes of alignment).
#
# Output: one "PASS|FAIL what" line per check, then the figures.

BEGIN { FRAME = 108; failures = 0 }

/^@/ { section = substr($1, 2); next }

section == "symbols" && NF >= 3 && $2 ~ /^[TtWw]$/ {
    addr = tolower($1); sub(/^0+/, "", addr)
    names_at[addr] = names_at[addr] " " $3
    addr_of[$3] = addr
    next
}

section == "su" && NF >= 2 {
    split($0, f, "\t")
    n = split(f[1], loc, ":")
    name = loc[n]
    bytes = f[2] + 0
    if (!(name in su_bytes) || bytes > su_bytes[name]) su_bytes[name] = bytes
    if (f[3] != "static") su_dynamic[name] = f[3]
    next
}

section == "indirect" {
    sub(/#.*/, "")
    if (NF < 2) next
    for (i = 2; i <= NF; i++) indirect_targets[$1] = indirect_targets[$1] " " $i
    next
}

section == "vectors" {
    for (i = 1; i <= NF; i++) vector_words[nvec++] = $i
    next
}

section == "disasm" && /^[0-9a-f]+ <[^>]+>:$/ {
    cur = $2; gsub(/[<>:]/, "", cur)
    addr = $1; sub(/^0+/, "", addr)
    fn_name_at[addr] = cur
    is_function[cur] = 1
    next
}

section == "disasm" && cur != "" && /^ *[0-9a-f]+:\t/ {
    split($0, part, "\t")
    mnem = part[2]; ops = part[3]
    # Every stack decrement in the body, added up: exact for a single
    # prologue, an upper bound when several paths push.
    if (mnem ~ /^push/ || (mnem ~ /^stmdb/ && ops ~ /^sp!/)) {
        prologue[cur] += 4 * count_regs(ops)
    } else if (mnem ~ /^vpush/) {
        prologue[cur] += (ops ~ /d[0-9]/ ? 8 : 4) * count_regs(ops)
    } else if (mnem ~ /^subw?(\.w)?$/ && ops ~ /^sp, / && match(ops, /#[0-9]+$/)) {
        prologue[cur] += substr(ops, RSTART + 1, RLENGTH - 1) + 0
    } else if (mnem ~ /^str/ && match(ops, /\[sp, #-[0-9]+\]!$/)) {
        prologue[cur] += substr(ops, RSTART + 7, RLENGTH - 9) + 0
    }
    if (mnem ~ /^(bl|blx|b|cbz|cbnz)(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.w|\.n)?$/ &&
        match(ops, /<[^>+]+>$/)) {
        target = substr(ops, RSTART + 1, RLENGTH - 2)
        if (target != cur) {
            add_edge(cur, target)
            if (!(cur in first_call)) first_call[cur] = target
        }
    } else if ((mnem ~ /^blx/ && ops ~ /^r[0-9]+$|^ip$/) ||
               (mnem ~ /^bx/ && ops !~ /^lr$/) ||
               (mnem ~ /^(mov|ldr)/ && ops ~ /^pc,/ && ops !~ /^pc, \[sp\]/)) {
        # (ldr pc, [sp], #n pops the return address: a return, not a call)
        has_indirect[cur] = 1
    }
    next
}

section == "limits" && $1 == "stack_size" { stack_size = $2 + 0; next }
section == "limits" && $1 == "servo_off" { servo_off = $2; next }

function count_regs(list,   body, n, items, i, lo, hi, r) {
    body = list; sub(/^[^{]*/, "", body); gsub(/[{}]/, "", body)
    n = split(body, items, /, */)
    r = 0
    for (i = 1; i <= n; i++) {
        if (items[i] ~ /-/) {
            split(items[i], lh, "-")
            lo = lh[1]; hi = lh[2]; gsub(/[^0-9]/, "", lo); gsub(/[^0-9]/, "", hi)
            r += hi - lo + 1
        } else if (items[i] != "") {
            r++
        }
    }
    return r
}

function add_edge(from, to) {
    if (index(" " callees[from] " ", " " to " ")) return
    callees[from] = callees[from] " " to
}

function frame_of(fn,   a, n, names, i) {
    if (fn in su_bytes) return su_bytes[fn]
    a = addr_of[fn]
    if (a != "") {
        n = split(names_at[a], names, " ")
        for (i = 1; i <= n; i++) if (names[i] in su_bytes) return su_bytes[names[i]]
    }
    from_prologue[fn] = 1
    return prologue[fn] + 0
}

# Depth-first, memoised; a function met again while on the path is a cycle.
function depth(fn,   n, kids, i, d, best, bestkid, t, m, tl, j) {
    if (fn in memo) return memo[fn]
    if (on_path[fn]) {
        recursion = recursion "\n    " fn " calls itself through " path_text(fn)
        return 0
    }
    on_path[fn] = 1
    path_stack[++path_len] = fn
    reached[fn] = 1
    if (fn in su_dynamic) dynamic = dynamic "\n    " fn " (" su_dynamic[fn] ")"
    kids = callees[fn]
    if (has_indirect[fn]) {
        if (fn in indirect_targets) {
            m = split(indirect_targets[fn], tl, " ")
            for (j = 1; j <= m; j++) {
                if (tl[j] in is_function) kids = kids " " tl[j]
            }
        } else {
            unresolved = unresolved "\n    " fn
        }
    }
    n = split(kids, list, " ")
    for (i = 1; i <= n; i++) kid[fn, i] = list[i]
    best = 0; bestkid = ""
    for (i = 1; i <= n; i++) {
        t = kid[fn, i]
        d = depth(t)
        if (d > best) { best = d; bestkid = t }
    }
    on_path[fn] = 0
    path_len--
    memo[fn] = frame_of(fn) + best
    worst_child[fn] = bestkid
    return memo[fn]
}

function path_text(fn,   i, s, started) {
    s = ""; started = 0
    for (i = 1; i <= path_len; i++) {
        if (path_stack[i] == fn) started = 1
        if (started) s = s path_stack[i] " -> "
    }
    return s fn
}

function chain(fn,   s) {
    s = fn "(" frame_of(fn) ")"
    while (worst_child[fn] != "") { fn = worst_child[fn]; s = s " > " fn "(" frame_of(fn) ")" }
    return s
}

function check(ok, what, detail) {
    if (ok) print "PASS " what
    else { print "FAIL " what detail; failures++ }
}

END {
    # Vector 0 is the initial stack pointer, 1 the reset handler.
    for (v = 1; v < nvec; v++) {
        w = vector_words[v]
        if (w ~ /^0+$/) continue
        a = sprintf("%x", hex(w) - hex(w) % 2)
        name = fn_name_at[a]
        if (name == "") { bad_vectors = bad_vectors " " v ":" w; continue }
        if (v == 1) { reset = name; continue }
        # The fault exceptions (NMI, HardFault, MemManage, BusFault,
        # UsageFault) and every vector left to the default handler must
        # switch the servo off before anything else.
        if ((v >= 2 && v <= 6) || name == "Default_Handler") {
            if (first_call[name] != servo_off && !(first_call[name] == "hal_halt_I" && first_call["hal_halt_I"] == servo_off))
                unsafe = unsafe "\n    vector " v " " name " calls " (first_call[name] == "" ? "nothing" : first_call[name]) " first"
        }
        if (!(name in handler_seen)) { handler_seen[name] = 1; handlers[nh++] = name }
    }
    thread = depth(reset)
    total = thread
    for (i = 0; i < nh; i++) {
        hd[i] = depth(handlers[i])
        total += hd[i] + FRAME
        if ("app_control_tick" in reached && control == "" && reaches(handlers[i], "app_control_tick"))
            control = handlers[i]
    }
    for (fn in reached) if (from_prologue[fn] && !(fn in su_bytes)) library = library " " fn "(" prologue[fn] + 0 ")"

    check(reset != "" && bad_vectors == "", "vector table resolves to functions", " (bad:" bad_vectors ")")
    check(servo_off != "" && unsafe == "", "fault and default handlers switch the servo off (" servo_off ") first", unsafe)
    check(recursion == "", "no recursion", recursion)
    check(unresolved == "", "every reachable indirect call has its targets in tests/stack_indirect.txt", unresolved)
    check(dynamic == "", "no dynamic stack frames (VLA, alloca)", dynamic)
    # The code-reading estimate used for library functions must never be
    # below GCC's own figure where both exist.
    for (fn in is_function)
        if (fn in su_bytes && prologue[fn] + 0 < su_bytes[fn])
            underestimate = underestimate "\n    " fn ": code " prologue[fn] + 0 " < .su " su_bytes[fn]
    check(underestimate == "", "frames read from code are at least the .su figure wherever both exist", underestimate)
    check(stack_size > 0 && total <= stack_size, "worst case " total " bytes within the reserved stack of " stack_size " bytes", "")

    print "thread mode: " thread " bytes: " chain(reset)
    for (i = 0; i < nh; i++) print "handler " handlers[i] ": " hd[i] " + " FRAME " frame bytes: " chain(handlers[i])
    if (control != "") print "control path (" control "): " depth(control) + FRAME " bytes with its exception frame"
    print "worst case, every handler nested on the deepest thread path: " total " of " stack_size " bytes"
    if (library != "") print "frames read from prologues (no .su):" library
    exit failures ? 1 : 0
}

function reaches(from, to,   seen_list) {
    delete visit
    return reach_walk(from, to)
}

function reach_walk(fn, to,   n, i, kids, l, m, tl, j) {
    if (fn == to) return 1
    if (fn in visit) return 0
    visit[fn] = 1
    kids = callees[fn]
    if (has_indirect[fn] && (fn in indirect_targets)) kids = kids " " indirect_targets[fn]
    n = split(kids, l, " ")
    for (i = 1; i <= n; i++) if (reach_walk(l[i], to)) return 1
    return 0
}

function hex(s,   i, v, c) {
    v = 0
    s = tolower(s)
    for (i = 1; i <= length(s); i++) {
        c = index("0123456789abcdef", substr(s, i, 1)) - 1
        v = v * 16 + c
    }
    return v
}
