#!/bin/sh
# The include rule of lib/ (make check-layers, run by make test): a file
# includes only from its own layer, from the layers below it in the graph of
# lib/README.md (the block that opens with ```layers, read here), and the
# public header; of the system's headers, <stdint.h> and <stddef.h> alone
# (and the compiler's <immintrin.h>, <emmintrin.h> in kernels/).
# Fails naming every include that breaks the rule.
cd "$(dirname "$0")/.." || exit 1
files=$(find lib -name '*.h' -o -name '*.cpp' -o -name '*.inc' | LC_ALL=C sort)
# shellcheck disable=SC2086 # the paths hold no spaces
awk '
function fail(msg) { print msg > "/dev/stderr"; bad = 1 }
# dir/../x.h as x.h: the path an include names, from the root.
function resolve(dir, target,    n, i, parts, out, k, m) {
    n = split(dir "/" target, parts, "/")
    m = 0
    for (i = 1; i <= n; i++) {
        if (parts[i] == "" || parts[i] == ".") continue
        if (parts[i] == ".." && m > 0 && out[m] != "..") { m--; continue }
        out[++m] = parts[i]
    }
    k = out[1]
    for (i = 2; i <= m; i++) k = k "/" out[i]
    return k
}
FNR == 1 { file = FILENAME; dir = file; sub(/\/[^\/]*$/, "", dir)
           split(file, p, "/"); layer = p[2] }
file == "lib/README.md" {
    if ($0 ~ /^```layers/) { graph = 1; next }
    if (graph && $0 ~ /^```/) { graph = 0; close_graph(); next }
    if (graph) sub(/#.*/, "")
    if (graph && NF > 0) { known[$1] = 1; for (i = 2; i <= NF; i++) if ($i != "-") on[$1, $i] = 1 }
    next
}
function close_graph(    changed, a, b, c, k, s) {
    do {
        changed = 0
        for (k in on) { split(k, s, SUBSEP); a = s[1]; b = s[2]
            for (c in known) if ((b, c) in on && !((a, c) in on)) { on[a, c] = 1; changed = 1 } }
    } while (changed)
    for (a in known) if ((a, a) in on) fail("lib/README.md: the layers form a loop through " a)
    if (length(known) == 0) fail("lib/README.md: no ```layers block")
}
/^[ \t]*#[ \t]*include/ {
    line = $0
    if (match(line, /<[^>]*>/)) {
        h = substr(line, RSTART + 1, RLENGTH - 2)
        # The compiler'"'"'s intrinsics (no library behind them) for the kernels'"'"' vector code.
        if ((h == "immintrin.h" || h == "emmintrin.h") && layer == "kernels") next
        if (h != "stdint.h" && h != "stddef.h") fail(file ":" FNR ": <" h ">: lib/ includes no system header but <stdint.h>, <stddef.h> (and <immintrin.h>, <emmintrin.h> in kernels/)")
        next
    }
    if (!match(line, /"[^"]*"/)) next
    t = resolve(dir, substr(line, RSTART + 1, RLENGTH - 2))
    if (t == "include/evoreg.h") next
    split(t, q, "/")
    if (q[1] != "lib" || q[3] == "") { fail(file ":" FNR ": " t ": outside the library"); next }
    if (q[2] == layer || (layer, q[2]) in on) next
    fail(file ":" FNR ": " layer "/ may not include " q[2] "/ (" t ")")
}
END {
    for (i = 2; i < ARGC; i++) {
        split(ARGV[i], p, "/")
        if (p[3] == "" || !(p[2] in known)) fail(ARGV[i] ": in no layer of lib/README.md")
    }
    exit bad
}
' lib/README.md $files && echo "  CHECK   lib/ includes follow the layers of lib/README.md"
