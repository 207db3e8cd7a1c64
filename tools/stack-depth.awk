# The engine of tools/stack-depth.sh (its header has the command line):
# worst-case stack depth of a linked Cortex-M image, from its disassembly
# and GCC's -fstack-usage reports.
#
# Input, one section after another, each announced by an "@NAME" line:
#   @options   "stack_size BYTES", "exception_frame BYTES", and optionally
#              "thread FUNCTION" (that function alone, no handlers),
#              "servo_off FUNCTION" (the fault vectors must call it first)
#   @symbols   nm -n --defined-only: "address type name"
#   @su        the .su files: "file:line:col:name<TAB>bytes<TAB>kind"
#   @indirect  "caller target..." per line: where a caller's indirect calls go
#   @vectors   od -An -tx4 of .isr_vector (absent with "thread")
#   @disasm    objdump -d --no-show-raw-insn
#
# A function's frame is its .su figure. A function without one (libc,
# libgcc) is read from its code: every stack decrement in the body added up
# (exact for one prologue, an upper bound when several paths push), and an
# instruction that moves sp in a way this reader does not know fails the
# check. A direct branch out of a function is a call of the function it
# lands in (a tail call, or libgcc's shared tails: an over-estimate); an
# indirect one (blx rN, bx rN, ldr pc) needs its targets in @indirect.
#
# Handlers nest: the bound is the thread's depth (Reset_Handler) plus, for
# every distinct handler of the vector table, its depth and the hardware's
# exception frame. NMI and HardFault count on their own even when they share
# a function with other vectors: their fixed priorities preempt every other
# handler, that one included. Names are per image: two static functions of
# one name merge into the larger, an over-estimate.
#
# Output: one "PASS what" or "FAIL what: why" line per check, the depths
# with their worst paths, and last "worst case N of LIMIT bytes" ("at
# least N" when another check failed). Exit status 1 when a check fails.

BEGIN { exception_frame = 108; nfunc = 0; nvec = 0; nlevel = 0 }

/^@/ { section = substr($1, 2); next }

section == "options" && NF == 2 {
    if ($1 == "stack_size") stack_size = $2 + 0
    else if ($1 == "exception_frame") exception_frame = $2 + 0
    else if ($1 == "thread") thread_root = $2
    else if ($1 == "servo_off") servo_off = $2
    next
}

section == "symbols" && NF >= 3 && $2 ~ /^[TtWw]$/ {
    addr = strip_zeros($1)
    names_at[addr] = names_at[addr] " " $3
    addr_of[$3] = addr
    next
}

section == "su" && NF >= 2 {
    split($0, field, "\t")
    n = split(field[1], loc, ":")
    name = loc[n]
    if (!(name in su_bytes) || field[2] + 0 > su_bytes[name]) su_bytes[name] = field[2] + 0
    if (field[3] != "static") su_dynamic[name] = field[3]
    next
}

section == "indirect" {
    sub(/#.*/, "")
    for (i = 2; i <= NF; i++) declared[$1] = declared[$1] " " $i
    next
}

section == "vectors" {
    for (i = 1; i <= NF; i++) vector_words[nvec++] = $i
    next
}

section == "disasm" && /^[0-9a-f]+ <[^>]+>:$/ {
    cur = $2
    gsub(/[<>:]/, "", cur)
    addr = strip_zeros($1)
    function_at[addr] = cur
    is_function[cur] = 1
    func_start[++nfunc] = hex(addr)
    func_name[nfunc] = cur
    next
}

section == "disasm" && cur != "" && /^ *[0-9a-f]+:\t/ {
    split($0, part, "\t")
    here = part[1]
    sub(/:$/, "", here)
    gsub(/ /, "", here)
    read_instruction(cur, here, part[2], part[3])
    next
}

function read_instruction(fn, where, mnem, ops,   bytes) {
    bytes = stack_decrement(mnem, ops)
    if (bytes > 0) {
        code_frame[fn] += bytes
    } else if (moves_sp_unknown(mnem, ops) && !(fn in unreadable)) {
        unreadable[fn] = mnem " " ops " at " where
    }
    if (mnem ~ /^(b|bl|blx|cbz|cbnz)(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.w|\.n)?$/ &&
        match(ops, /[0-9a-f]+ <[^>]+>$/)) {
        branch_from[++nbranch] = fn
        branch_to[nbranch] = hex(substr(ops, RSTART, index(substr(ops, RSTART), " ") - 1))
        branch_where[nbranch] = where
    } else if ((mnem ~ /^blx/ && ops ~ /^(r[0-9]+|ip|sl|fp)$/) ||
               (mnem ~ /^bx/ && ops != "lr") ||
               (mnem ~ /^(mov|ldr)/ && ops ~ /^pc,/ && ops !~ /^pc, \[sp\]/) ||
               (mnem ~ /^ldm/ && ops ~ /pc}$/ && ops !~ /^sp!?,/)) {
        # ("ldr pc, [sp], #4" and "ldmia sp!, {..., pc}" are returns.)
        if (!(fn in indirect_at)) indirect_at[fn] = mnem " " ops " at " where
    }
}

# Bytes an instruction takes off the stack, 0 if it does not.
function stack_decrement(mnem, ops) {
    if (mnem ~ /^push/ || (mnem ~ /^stm(db|fd)/ && ops ~ /^sp!/)) return 4 * count_regs(ops)
    if (mnem ~ /^vpush/ || (mnem ~ /^vstm(db|fd)/ && ops ~ /^sp!/))
        return (ops ~ /d[0-9]/ ? 8 : 4) * count_regs(ops)
    if (mnem ~ /^subw?(\.w)?$/ && ops ~ /^sp, (sp, )?#[0-9]+$/) {
        match(ops, /#[0-9]+$/)
        return substr(ops, RSTART + 1) + 0
    }
    if (mnem ~ /^(str|vstr)/ && match(ops, /\[sp, #-[0-9]+\]!$/))
        return substr(ops, RSTART + 7, RLENGTH - 9) + 0
    return 0
}

# An instruction that sets sp other than by a known push or pop.
function moves_sp_unknown(mnem, ops) {
    if (mnem ~ /^msr/ && ops ~ /^(msp|psp|MSP|PSP)/) return 1
    if (ops !~ /^sp(!|,|$)/ || mnem ~ /^(cmp|cmn|tst|teq)/) return 0
    if (mnem ~ /^(ldm(ia|fd)?|vldm(ia)?|vpop|pop)(\.w)?$/ && ops ~ /^sp!/) return 0
    if (mnem ~ /^add(\.w)?$/ && ops ~ /^sp, (sp, )?#[0-9]+$/) return 0
    if (mnem ~ /^(str|stm|vstr)/ && ops !~ /^sp!/) return 0
    return 1
}

function count_regs(list,   body, n, items, i, bounds, r) {
    body = list
    sub(/^[^{]*/, "", body)
    gsub(/[{}]/, "", body)
    n = split(body, items, /, */)
    r = 0
    for (i = 1; i <= n; i++) {
        if (items[i] ~ /-/) {
            split(items[i], bounds, "-")
            gsub(/[^0-9]/, "", bounds[1])
            gsub(/[^0-9]/, "", bounds[2])
            r += bounds[2] - bounds[1] + 1
        } else if (items[i] != "") {
            r++
        }
    }
    return r
}

function strip_zeros(a) {
    a = tolower(a)
    sub(/^0+/, "", a)
    return a == "" ? "0" : a
}

function hex(s,   i, v) {
    v = 0
    s = tolower(s)
    for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v
}

# The function whose code holds address a ("" before the first one).
function containing(a,   lo, hi, mid) {
    if (nfunc == 0 || a < func_start[1]) return ""
    lo = 1
    hi = nfunc
    while (lo < hi) {
        mid = int((lo + hi + 1) / 2)
        if (func_start[mid] <= a) lo = mid
        else hi = mid - 1
    }
    return func_name[lo]
}

function add_edge(from, to) {
    if (index(callees[from] " ", " " to " ")) return
    callees[from] = callees[from] " " to
    if (!(from in first_call)) first_call[from] = to
}

function frame_of(fn,   n, names, i) {
    if (fn in su_bytes) return su_bytes[fn]
    n = split(names_at[addr_of[fn]], names, " ")
    for (i = 1; i <= n; i++) if (names[i] in su_bytes) return su_bytes[names[i]]
    from_code[fn] = 1
    return code_frame[fn] + 0
}

# Deepest stack of fn and what it calls, memoised; worst_child[] keeps the
# path. A function met again while on the path is recursion.
function depth(fn,   kids, n, list, i, d, best, t) {
    if (fn in memo) return memo[fn]
    if (on_path[fn]) {
        recursion = recursion "; " path_text(fn)
        return 0
    }
    # (A declared target absent from the image fails its own check.)
    if (!(fn in is_function)) return 0
    on_path[fn] = 1
    path_stack[++path_len] = fn
    if (fn in su_dynamic) dynamic = dynamic " " fn " (" su_dynamic[fn] ")"
    kids = callees[fn]
    if (fn in indirect_at) {
        if (fn in declared) kids = kids " " declared[fn]
        else undeclared = undeclared "; " fn " (" indirect_at[fn] ")"
    }
    n = split(kids, list, " ")
    best = 0
    worst_child[fn] = ""
    for (i = 1; i <= n; i++) {
        t = list[i]
        d = depth(t)
        if (d > best) {
            best = d
            worst_child[fn] = t
        }
    }
    on_path[fn] = 0
    path_len--
    memo[fn] = frame_of(fn) + best
    if ((fn in from_code) && (fn in unreadable)) unread = unread "; " fn ": " unreadable[fn]
    return memo[fn]
}

function path_text(fn,   i, s, started) {
    s = ""
    started = 0
    for (i = 1; i <= path_len; i++) {
        if (path_stack[i] == fn) started = 1
        if (started) s = s path_stack[i] " > "
    }
    return s fn
}

function chain(fn,   s) {
    s = fn "(" frame_of(fn) ")"
    while (worst_child[fn] != "") {
        fn = worst_child[fn]
        s = s " > " fn "(" frame_of(fn) ")"
    }
    return s
}

function check(ok, what, why) {
    if (ok) {
        print "PASS " what
    } else {
        sub(/^;? /, "", why)
        print "FAIL " what ": " why
        failures++
    }
}

# Does fn call servo_off before anything else, itself or through its first
# callees (a halt routine that starts with it)?
function servo_first(fn,   steps) {
    for (steps = 0; steps < 4 && fn != ""; steps++) {
        if (first_call[fn] == servo_off) return 1
        fn = first_call[fn]
    }
    return 0
}

function find_handlers(   v, w, name, key) {
    # Vector 0 is the initial stack pointer, 1 the reset handler.
    for (v = 1; v < nvec; v++) {
        w = vector_words[v]
        if (w ~ /^0+$/) continue
        name = function_at[strip_zeros(sprintf("%x", hex(w) - hex(w) % 2))]
        if (name == "") {
            bad_vectors = bad_vectors " " v ":" w
            continue
        }
        if (v == 1) {
            reset = name
            continue
        }
        # The faults (NMI, HardFault, MemManage, BusFault, UsageFault) and
        # the vectors left to the default handler: servo off first.
        if (servo_off != "" && (v <= 6 || name == "Default_Handler") && !servo_first(name))
            unsafe = unsafe "; vector " v " " name " calls " \
                (first_call[name] == "" ? "nothing" : first_call[name]) " first"
        key = v == 2 ? "NMI" : v == 3 ? "HardFault" : name
        if (!(key in level_seen)) {
            level_seen[key] = 1
            level_name[nlevel] = key == name ? name : key " (" name ")"
            level_fn[nlevel++] = name
        }
    }
}

END {
    for (i = 1; i <= nbranch; i++) {
        target = containing(branch_to[i])
        if (target == "") {
            unknown = unknown " " branch_from[i] "->" sprintf("%x", branch_to[i]) " (at " branch_where[i] ")"
        } else if (target != branch_from[i]) {
            add_edge(branch_from[i], target)
        }
    }
    if (thread_root == "") {
        find_handlers()
        thread_root = reset
        check(reset != "" && bad_vectors == "", "the vector table points at functions",
            "reset " (reset == "" ? "missing" : reset) ", bad vectors" bad_vectors)
    } else if (!(thread_root in is_function)) {
        check(0, "the root function is in the image", thread_root " is not")
    }
    thread = depth(thread_root)
    total = thread
    for (i = 0; i < nlevel; i++) {
        level_depth[i] = depth(level_fn[i])
        total += level_depth[i] + exception_frame
    }
    for (fn in from_code) if (!(fn in su_bytes)) library = library " " fn "(" code_frame[fn] + 0 ")"
    for (fn in declared) {
        n = split(declared[fn], list, " ")
        for (i = 1; i <= n; i++)
            if ((fn in indirect_at) && !(list[i] in is_function)) absent = absent " " fn ":" list[i]
    }
    for (fn in is_function)
        if ((fn in su_bytes) && code_frame[fn] + 0 < su_bytes[fn])
            underestimate = underestimate "; " fn ": code " code_frame[fn] + 0 " < .su " su_bytes[fn]

    if (servo_off != "")
        check(unsafe == "", "fault and default vectors call " servo_off " first", unsafe)
    check(recursion == "", "no recursion", recursion)
    check(undeclared == "", "every indirect call reached has declared targets",
        undeclared " (declare CALLER:TARGET)")
    check(absent == "", "every declared indirect target is in the image", absent)
    check(unknown == "", "every call lands in a known function", unknown)
    check(dynamic == "", "no dynamic stack frames (VLA, alloca)", dynamic)
    check(unread == "", "frames without .su read from their code", unread)
    check(underestimate == "", "frames read from code are at least the .su figure wherever both exist",
        underestimate)
    incomplete = failures
    check(stack_size > 0 && total <= stack_size, "worst case within the stack of " stack_size " bytes",
        total " bytes needed")

    print "thread " thread_root ": " thread " bytes: " chain(thread_root)
    for (i = 0; i < nlevel; i++)
        print "handler " level_name[i] ": " level_depth[i] " + " exception_frame " exception frame: " \
            chain(level_fn[i])
    if (library != "") print "frames read from code (no .su):" library
    print "worst case " (incomplete ? "at least " : "") total " of " stack_size " bytes" \
        (nlevel ? ", every handler nested on the thread" : "") (incomplete ? " (a check above failed)" : "")
    exit failures ? 1 : 0
}
