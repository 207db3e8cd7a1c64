# Worst-case stack from one root function over GCC's call graphs
# (-fcallgraph-info=su, one .ci file per object):
#   awk -v root=model_step -f bench/stack_depth.awk build/bench-arm/obj/model/*.ci
# Functions without a frame size in the graphs (libgcc helpers) count 0 and
# are listed. The model has no recursion, so the walk ends.
function title_of(line) {
    match(line, /title: "[^"]*"/)
    return substr(line, RSTART + 8, RLENGTH - 9)
}
function attr(line, key,   s) {
    if (!match(line, key ": \"[^\"]*\"")) return ""
    s = substr(line, RSTART, RLENGTH)
    sub(key ": \"", "", s)
    sub(/"$/, "", s)
    return s
}
/^node:/ {
    t = title_of($0)
    if (match($0, /[0-9]+ bytes/)) {
        frame[t] = substr($0, RSTART, RLENGTH) + 0
    }
}
/^edge:/ {
    s = attr($0, "sourcename")
    d = attr($0, "targetname")
    callees[s] = callees[s] " " d
}
function worst(f,   list, n, i, best, w) {
    if (f in memo) return memo[f]
    if (!(f in frame)) unknown[f] = 1
    n = split(callees[f], list, " ")
    best = 0
    for (i = 1; i <= n; ++i) {
        w = worst(list[i])
        if (w > best) { best = w; via[f] = list[i] }
    }
    memo[f] = frame[f] + best
    return memo[f]
}
END {
    total = worst(root)
    path = root
    for (f = root; f in via; f = via[f]) path = path " > " via[f]
    printf "%d bytes: %s\n", total, path
    for (u in unknown) printf "  (no frame size for %s: counted 0)\n", u
}
