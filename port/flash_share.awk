# Flash of a linked firmware by origin, from GNU ld's map (-Wl,-Map): the
# input sections placed in the output sections stored in flash (.text with
# the read-only data, .ARM.exidx, and .data's initial values), summed for
# the library archive (libevoreg-q16.a), libgcc and the rest (the
# firmware's own code). Alignment fill between sections is not counted.
#   awk -f port/flash_share.awk MAP            -> "LIBRARY LIBGCC FIRMWARE"
#   awk -v members=1 -f port/flash_share.awk MAP -> bytes per library object
/^Linker script and memory map/ { in_map = 1; next }
!in_map { next }
# An output section: its name at the line's start.
/^\.[A-Za-z_.]/ { out = $1; next }
# An input section: " .name addr size file", or its name alone on one line
# and "addr size file" on the next.
/^ \.[^ ]/ {
    if (NF == 1) { pending = 1; next }
    if (NF >= 4) account($3, $4)
    pending = 0
    next
}
pending && NF == 3 && $1 ~ /^0x/ { account($2, $3) }
{ pending = 0 }

function account(size_hex, file,    n) {
    pending = 0
    if (out != ".text" && out != ".ARM.exidx" && out != ".data") return
    n = hex(size_hex)
    if (file ~ /libevoreg-q16\.a\(/) {
        lib += n
        sub(/.*\(/, "", file); sub(/\).*/, "", file)
        per[file] += n
    } else if (file ~ /libgcc\.a\(/) gcc += n
    else fw += n
}

# mawk has no strtonum.
function hex(s,    i, v) {
    s = tolower(s); sub(/^0x/, "", s); v = 0
    for (i = 1; i <= length(s); ++i) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v
}

END {
    if (members) {
        for (m in per) printf "%6d %s\n", per[m], m | "sort -rn"
        close("sort -rn")
    } else printf "%d %d %d\n", lib, gcc, fw
}
