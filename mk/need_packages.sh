#!/bin/sh
# The packages a make goal needs, checked once per top-level make (the
# Makefile's DEPS step): usage: need_packages.sh PACKAGE=PROBE...
#
# On Debian (dpkg-query present) each PACKAGE is a Debian package: the
# missing ones are installed with apt-get when run as root; otherwise the
# script stops with the exact command to run. Off Debian no package is
# claimed missing: each PROBE looks for what the package provides instead,
# and the script names what is not found:
#   header:NAME   a C header the compiler ($CC, $PKG_CFLAGS) finds
#   cmd:NAME      a program on PATH
#   python:NAME   a module that $PYTHON imports
#   fuzzer        clang links a -fsanitize=fuzzer program ($FUZZ_CC)
# Everything goes to stderr (the Makefile runs this in $(shell)).
exec 1>&2

probe() {
	case $1 in
	header:*)
		printf '#include <stdarg.h>\n#include <stddef.h>\n#include <stdint.h>\n#include <setjmp.h>\n#include <%s>\n' \
			"${1#header:}" | ${CC:-cc} $PKG_CFLAGS -E -x c - -o /dev/null 2>/dev/null ;;
	cmd:*) command -v "${1#cmd:}" > /dev/null 2>&1 ;;
	python:*) "${PYTHON:-python3}" -c "import ${1#python:}" > /dev/null 2>&1 ;;
	fuzzer)
		tmp=$(mktemp -d) &&
		printf 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { (void)d; (void)n; return 0; }\n' > "$tmp/f.c" &&
		"${FUZZ_CC:-clang}" -fsanitize=fuzzer "$tmp/f.c" -o "$tmp/f" > /dev/null 2>&1
		status=$?; rm -rf "$tmp"; return $status ;;
	*) echo "need_packages.sh: unknown probe $1"; exit 2 ;;
	esac
}

if command -v dpkg-query > /dev/null 2>&1; then
	missing=""
	for pair in "$@"; do
		p=${pair%%=*}
		dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
	done
	[ -z "$missing" ] && exit 0
	if [ "$(id -u)" = 0 ]; then
		echo "  APT    $missing"
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
		exit $?
	fi
	echo "missing Debian packages:$missing; run: sudo apt-get install -y --no-install-recommends$missing"
	exit 1
fi

# Not Debian: look for the headers and tools themselves.
missing=""
for pair in "$@"; do
	probe "${pair#*=}" || missing="$missing
  ${pair#*=} (Debian's ${pair%%=*})"
done
[ -z "$missing" ] && exit 0
echo "not found (no dpkg-query: not Debian, so install them with this system's package manager):$missing"
exit 1
