# Worst-case stack depth of a firmware image from GCC's call graphs
# (-fcallgraph-info=su: one .ci file per object), against the stack region.
# GCC names a static function FILE:NAME, e.g. firmware/main.c:control_tick.
#
#   awk -f tools/stack-depth.awk -v limit=BYTES -v thread=Reset_Handler \
#       -v handlers="TIM5_IRQHandler USART1_IRQHandler ..." \
#       -v indirect="TIM5_IRQHandler:control_tick" FILES.ci
#
# The bound is the thread's deepest path plus, for every handler, its
# deepest path and an exception frame with the FPU context (26 words and
# the alignment word: 108 bytes), as if every handler nested at once: a
# handler at each priority level can preempt the one below. An indirect
# call must be resolved by `indirect` (caller:callee, space-separated);
# recursion, a dynamic frame or an unresolved indirect call fails the
# check. Functions without a call graph (libc, libgcc) count
# LIBRARY_FRAME bytes each and are listed. Names are per image, so two
# static functions of one name merge into the larger: an over-estimate.
BEGIN {
    EXCEPTION_FRAME = 108
    LIBRARY_FRAME = 64
    failed = 0
    n = split(indirect, pairs, " ")
    for (i = 1; i <= n; ++i) {
        colon = index(pairs[i], ":")
        resolved[substr(pairs[i], 1, colon - 1)] = substr(pairs[i], colon + 1)
    }
}

function quoted(line, key,    start, rest) {
    start = index(line, key ": \"")
    if (start == 0) {
        return ""
    }
    rest = substr(line, start + length(key) + 3)
    return substr(rest, 1, index(rest, "\"") - 1)
}

/^node:/ {
    name = quoted($0, "title")
    label = quoted($0, "label")
    if (match(label, /[0-9]+ bytes \([a-z,]+\)/)) {
        split(substr(label, RSTART, RLENGTH), part, " ")
        bytes = part[1] + 0
        if (part[3] != "(static)") {
            printf "stack-depth: %s has a %s frame\n", name, part[3]
            failed = 1
        }
        if (!(name in frame) || bytes > frame[name]) {
            frame[name] = bytes
        }
        # A weak definition is named FILE:NAME too, but called as NAME.
        base = name
        sub(/^.*:/, "", base)
        if (base != name) {
            qualified[base] = name
        }
    }
}

/^edge:/ {
    from = quoted($0, "sourcename")
    to = quoted($0, "targetname")
    if (to == "__indirect_call") {
        if (!(from in resolved)) {
            printf "stack-depth: unresolved indirect call in %s\n", from
            failed = 1
            next
        }
        to = resolved[from]
    }
    key = from SUBSEP to
    if (!(key in edge)) {
        edge[key] = 1
        callees[from] = callees[from] " " to
    }
}

# Deepest stack below and including f; sets worst_next[f] for the path.
function depth(f,    own, best, list, n, i, d) {
    if (f in memo) {
        return memo[f]
    }
    if (f in visiting) {
        printf "stack-depth: recursion through %s\n", f
        failed = 1
        return 0
    }
    visiting[f] = 1
    if (!(f in frame) && !(f in callees) && (f in qualified)) {
        memo[f] = depth(qualified[f])
        worst_next[f] = qualified[f]
        delete visiting[f]
        return memo[f]
    }
    if (f in frame) {
        own = frame[f]
    } else {
        own = LIBRARY_FRAME
        library[f] = 1
    }
    best = 0
    n = split(callees[f], list, " ")
    for (i = 1; i <= n; ++i) {
        d = depth(list[i])
        if (d > best) {
            best = d
            worst_next[f] = list[i]
        }
    }
    delete visiting[f]
    memo[f] = own + best
    return memo[f]
}

function path(f,    text) {
    text = f
    while (f in worst_next) {
        f = worst_next[f]
        text = text " > " f
    }
    return text
}

END {
    total = depth(thread)
    printf "stack-depth: %-18s %5d bytes  %s\n", thread, total, path(thread)
    n = split(handlers, list, " ")
    for (i = 1; i <= n; ++i) {
        if (!(list[i] in frame)) {
            printf "stack-depth: no call graph for handler %s\n", list[i]
            failed = 1
            continue
        }
        d = depth(list[i]) + EXCEPTION_FRAME
        total += d
        printf "stack-depth: %-18s %5d bytes  %s (+%d exception frame)\n", list[i], d,
            path(list[i]), EXCEPTION_FRAME
    }
    names = ""
    for (f in library) {
        names = names " " f
    }
    if (names != "") {
        printf "stack-depth: without a call graph, %d bytes each:%s\n", LIBRARY_FRAME, names
    }
    printf "stack-depth: worst case %d of %d bytes\n", total, limit
    if (total > limit + 0) {
        printf "stack-depth: the stack region is too small\n"
        failed = 1
    }
    exit failed
}
