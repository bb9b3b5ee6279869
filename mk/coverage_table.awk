# make coverage's summary from gcovr's CSV reports (one per set: the file's
# name, less .csv, names the set): a table of lib/ with the float and the
# fixed build side by side, one of tools/, then each set's totals.
# Usage: awk -f coverage_table.awk lib-float.csv lib-fixed.csv tools.csv
function pct(covered, total) { return total ? sprintf("%5.1f%%", 100 * covered / total) : "    - " }
function cell(set, f) {
	if (!((set, f) in lt)) return sprintf("%-22s", "")
	return sprintf("%s %s %-7s", pct(lc[set, f], lt[set, f]), pct(bc[set, f], bt[set, f]),
		bt[set, f] - bc[set, f] ? "(" bt[set, f] - bc[set, f] " br)" : "")
}
FNR == 1 {
	set = FILENAME; sub(/.*\//, "", set); sub(/\.csv$/, "", set)
	sets[++nsets] = set
	next
}
{
	split($0, v, ",")
	f = v[1]
	if (!(f in known)) { known[f] = 1; files[++nfiles] = f }
	lt[set, f] = v[2]; lc[set, f] = v[3]; bt[set, f] = v[5]; bc[set, f] = v[6]
	LT[set] += v[2]; LC[set] += v[3]; BT[set] += v[5]; BC[set] += v[6]
}
END {
	print "Coverage by the tests: lines, branches and (br) the branches not taken; branches without"
	print "those GCC adds for exceptions and those on lines with no code of their own (gcovr"
	print "--exclude-throw-branches --exclude-unreachable-branches)."
	print ""
	printf "%-40s %-22s %s\n", "", "float build", "fixed build"
	printf "%-40s %-22s %s\n", "file", " lines  branches", " lines  branches"
	for (i = 1; i <= nfiles; i++) if (files[i] ~ /^lib\//)
		printf "%-40s %s %s\n", files[i], cell("lib-float", files[i]), cell("lib-fixed", files[i])
	print ""
	printf "%-40s %s\n", "file", " lines  branches"
	for (i = 1; i <= nfiles; i++) if (files[i] ~ /^tools\//)
		printf "%-40s %s\n", files[i], cell("tools", files[i])
	print ""
	for (i = 1; i <= nsets; i++)
		printf "  TOTAL   %-9s lines %s (%d of %d), branches %s (%d of %d)\n", sets[i],
			pct(LC[sets[i]], LT[sets[i]]), LC[sets[i]], LT[sets[i]],
			pct(BC[sets[i]], BT[sets[i]]), BC[sets[i]], BT[sets[i]]
}
