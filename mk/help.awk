# make help: the targets (rule lines with a `## ` comment) and the variables
# (`## NAME text` lines) of the Makefiles given, in their order.
/^[a-zA-Z0-9_][a-zA-Z0-9_ -]*:.*## / {
	split($0, parts, ":")
	text = $0; sub(/^[^#]*## /, "", text)
	n = split(parts[1], names, " ")
	for (i = 1; i <= n; i++) if (!(names[i] in seen)) { seen[names[i]] = 1; t[++nt] = sprintf("  %-19s %s", names[i], text) }
	next
}
/^## [A-Z][A-Z0-9_]* / {
	name = $2; text = $0; sub(/^## [A-Z][A-Z0-9_]* +/, "", text)
	if (!(name in vseen)) { vseen[name] = 1; v[++nv] = sprintf("  %-19s %s", name, text) }
}
END {
	print "Targets (make TARGET):"
	for (i = 1; i <= nt; i++) print t[i]
	print ""
	print "Variables (make TARGET NAME=value):"
	for (i = 1; i <= nv; i++) print v[i]
}
