# The suite's score table and totals from the rows of truthscore (with the
# gate mark and the kind, none or effect, in front: suite.sh). mode=gate
# prints the gate's checks and tally instead.
BEGIN { FS = "\t" }
$1 == "ROW" {
    n++
    gate[n] = $2; kind[n] = $3; name[n] = $4; exc[n] = $5; truth[n] = $6; got[n] = $7
    size[n] = $8; Tt[n] = $9; Tg[n] = $10; Terr[n] = $11; Tin[n] = $12
    before[n] = $13; after[n] = $14; ratio[n] = $15; fd[n] = $16; vok[n] = $17; Tok[n] = $18
    rok[n] = $19; pass[n] = $20; why[n] = $21
    next
}
$1 == "DETECT" {
    key = $2
    dn[key]++; dhit[key] += $5
    dsizes[key] = dsizes[key] (dsizes[key] == "" ? "" : ", ") $3 ($4 == "free" ? "" : " " $4) ($5 ? "" : " (missed)")
    if (!(key in dorder)) { dorder[key] = ++nd; dname[nd] = key }
}
END {
    none_n = 0; none_fd = 0; none_pass = 0
    for (i = 1; i <= n; ++i) {
        if (kind[i] == "none") {
            none_n++; none_fd += (fd[i] == 1 || pass[i] != "PASS" && truth[i] == "-"); none_pass += pass[i] == "PASS"
        } else {
            eff_n++; eff_pass += pass[i] == "PASS"; eff_vok += vok[i] == 1; eff_fd += fd[i] == 1
        }
        if (truth[i] != "-") { t_n++; t_ok += Tok[i] == 1 }
        if (truth[i] !~ /^(none|-)$/ && got[i] == "none") eff_none++
        if (truth[i] ~ /@/ && kind[i] != "none") { pk_n++; pk_ok += why[i] !~ /peak/ }
    }
    if (mode == "gate") {
        checks = 0; ok = 0
        for (i = 1; i <= n; ++i) {
            if (gate[i] != "gate") continue
            checks++
            if (pass[i] == "PASS") ok++
            else printf "FAIL: %s (%s): %s (truth %s, got %s)\n", name[i], exc[i], why[i], truth[i], got[i]
        }
        checks++
        if (none_n > 0 && none_fd == 0) ok++
        else printf "FAIL: false discoveries on %d of %d no-effect sets\n", none_fd, none_n
        printf "trace suite gate: %d gated cases, false-discovery rate %d/%d on the no-effect sets\n", checks - 1, none_fd, none_n
        printf "trace_suite_gate: %d/%d tests ok\n", ok, checks
        exit ok != checks
    }
    print "| case | gate | run | truth | trace says | size error | T true -> got (s) | T error (ms) | T in interval | held-out RMS before -> after (rad) | pass | why not |"
    print "|---|---|---|---|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= n; ++i)
        printf "| %s | %s | %s | %s | %s | %s | %s -> %s | %s | %s | %s -> %s (x%s) | %s | %s |\n", name[i], gate[i], exc[i], truth[i], got[i],
            size[i], Tt[i], Tg[i], Terr[i], Tin[i], before[i], after[i], ratio[i], pass[i] == "PASS" ? "yes" : "**no**", why[i]
    print ""
    printf "Cases with effects: %d of %d pass (%d with the right verdict; %d named an effect that is not there; %d said none).\n", eff_pass, eff_n, eff_vok, eff_fd, eff_none
    printf "No-effect sets: %d of %d pass; false-discovery rate %d/%d.\n", none_pass, none_n, none_fd, none_n
    printf "T within 0.01 s: %d of %d. Out-of-library spectral lines found within 10 %%: %d of %d.\n", t_ok, t_n, pk_ok, pk_n
    print "Detection rate per library effect (sizes, SI; servo runs marked):"
    for (k = 1; k <= nd; ++k) {
        key = dname[k]
        printf "  %-20s %d/%d  (%s)\n", key, dhit[key], dn[key], dsizes[key]
    }
}
