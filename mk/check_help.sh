#!/bin/sh
# make check-help: `make help` must name every target the Makefiles define
# for users and every variable they read from the command line.
#   targets:   every rule without a "/", "." or "%" in its name, from make's
#              database (make -pRrq), in both modes, less HELP_INTERNAL;
#   variables: every `NAME ?=` of the Makefiles, and every $(NAME) they
#              read that neither they nor make define (V, DESTDIR, ...).
# Usage: check_help.sh MAKE
make=${1:-make}
set -e
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$make" --no-print-directory -s help DEPS=no > "$tmp/help"
for mode in float fixed; do
	"$make" --no-print-directory -pRrq -f Makefile DEPS=yes MODE=$mode help 2>/dev/null || true
done > "$tmp/db"
files=$(awk '/^MAKEFILE_LIST :?= /{for (i = 3; i <= NF; i++) print $i}' "$tmp/db" | sort -u)
internal=$(awk '/^HELP_INTERNAL :?= /{for (i = 3; i <= NF; i++) print $i}' "$tmp/db" | sort -u)

# The targets: rule lines of the database (not its comments or recipes).
awk '/^[a-zA-Z][a-zA-Z0-9_-]*:/ && !/^[a-zA-Z0-9_-]+ :?=/ {sub(/:.*/, ""); print}' "$tmp/db" | sort -u > "$tmp/targets"
awk '/^  [^ ]/ && seen {print $1} /^Targets/{seen=1} /^$/{seen=0}' "$tmp/help" | sort -u > "$tmp/helped"
missing=$(comm -23 "$tmp/targets" "$tmp/helped" | grep -vxF "$(printf '%s\n' $internal Makefile)" || true)

# The variables: defined with ?=, or read and never defined.
grep -hoE '^[A-Z][A-Z0-9_]* *\?=' $files | sed 's/ *?=//' > "$tmp/vars"
awk '/^# (makefile|default|automatic|environment|command line)/{getline; sub(/ .*/, ""); print}' "$tmp/db" | sort -u > "$tmp/defined"
grep -hoE '\$\(([A-Z][A-Z0-9_]*)\)' $files | sed 's/^..//; s/.$//' | sort -u > "$tmp/read"
comm -23 "$tmp/read" "$tmp/defined" >> "$tmp/vars"
awk '/^Variables/{seen=1; next} seen && /^  [^ ]/{print $1}' "$tmp/help" | sort -u > "$tmp/vhelped"
vmissing=$(sort -u "$tmp/vars" | grep -vxE 'MAKE|MAKEFLAGS|MAKELEVEL|MAKECMDGOALS|MAKEFILE_LIST|CURDIR|SHELL' | comm -23 - "$tmp/vhelped")

if [ -n "$missing$vmissing" ]; then
	[ -z "$missing" ] || echo "make help names no line for the targets:" $missing \
		"(add a '## text' comment to the rule, or the name to HELP_INTERNAL)" >&2
	[ -z "$vmissing" ] || echo "make help names no line for the variables:" $vmissing \
		"(add a '## NAME text' line beside its definition)" >&2
	exit 1
fi
echo "  CHECK   make help names all $(wc -l < "$tmp/helped") targets and $(wc -l < "$tmp/vhelped") variables"
