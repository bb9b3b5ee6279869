# The manual's markdown (tools/evoreg.1.md) as a roff man page, for
# `make install`: the subset the manual uses (a "# name(section)" title,
# ## and ### headings, paragraphs, fenced blocks, "- " lists, tables, and
# `code` and **bold** inline). Run as
#   awk -v date=YYYY-MM-DD -v version=X.Y.Z -f tools/md2man.awk tools/evoreg.1.md

# roff-safe text: backslashes escaped, and a leading . or ' neutralised.
function escape(s) {
    gsub(/\\/, "\\e", s)
    if (s ~ /^[.']/) s = "\\&" s
    return s
}

function inline(s) {
    s = escape(s)
    while (match(s, /\*\*[^*]+\*\*/)) s = substr(s, 1, RSTART - 1) "\\fB" substr(s, RSTART + 2, RLENGTH - 4) "\\fR" substr(s, RSTART + RLENGTH)
    while (match(s, /`[^`]+`/)) s = substr(s, 1, RSTART - 1) "\\fB" substr(s, RSTART + 1, RLENGTH - 2) "\\fR" substr(s, RSTART + RLENGTH)
    gsub(/-/, "\\-", s)
    return s
}

function trim(s) { gsub(/^[ \t]+|[ \t]+$/, "", s); return s }

BEGIN { fenced = 0 }

fenced && /^```/ { print ".fi"; print ".RE"; fenced = 0; next }
fenced { print escape($0); next }
/^```/ { print ".PP"; print ".RS 2"; print ".nf"; fenced = 1; next }

/^# / {
    title = substr($0, 3)
    name = title; sub(/\(.*/, "", name)
    section = title; sub(/.*\(/, "", section); sub(/\).*/, "", section)
    printf ".TH %s %s \"%s\" \"evoreg %s\" \"evoreg manual\"\n", toupper(name), section, date, version
    next
}
/^## / { print ".SH " toupper(substr($0, 4)); next }
/^### / { print ".SS " inline(substr($0, 5)); next }

# Tables: the header row and the rule are dropped; each row becomes a
# tagged paragraph, its first cell the tag, the others the text.
/^\|/ {
    if ($0 ~ /^\|[ -:|]+\|$/) next
    n = split($0, cell, "|")
    if (!in_table) { in_table = 1; next }  # the header row
    print ".TP"
    print inline(trim(cell[2]))
    text = ""
    for (i = 3; i < n; ++i) text = text (text == "" ? "" : " ") trim(cell[i])
    print inline(text)
    next
}
{ in_table = 0 }

/^- / { print ".IP \\(bu 2"; print inline(substr($0, 3)); next }
/^[ \t]*$/ { print ".PP"; next }
{ print inline($0) }
