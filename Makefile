# evoreg - every build from one Makefile. `make help` lists the targets and
# the variables read from the command line: each target's `## ` comment on
# its rule line, each variable's `## NAME text` line beside its definition
# (`make check-help`, run by `make test`, fails on one left out).

SHELL := /bin/bash

VERSION := $(shell awk '/define EVOREG_VERSION_(MAJOR|MINOR|PATCH)/{v=v sep $$3; sep="."} END{print v}' include/evoreg.h)
MAJOR   := $(firstword $(subst ., ,$(VERSION)))

## CC          the C compiler (cc)
## CXX         the C++ compiler (c++)
## CPPFLAGS    extra preprocessor flags for the library and the tool
## CFLAGS      C flags (-O2 -g); our own warnings are added whatever it is
## CXXFLAGS    C++ flags (-O2 -g)
## LDFLAGS     linker flags
## LDLIBS      extra libraries for the shared library and the tool
## AR          the archiver (ar)
## PREFIX      install prefix (/usr/local)
## DESTDIR     staging root prepended to PREFIX by make install
## V           V=1 echoes the commands
CC       ?= cc
CXX      ?= c++
CFLAGS   ?= -O2 -g
CXXFLAGS ?= -O2 -g
PREFIX   ?= /usr/local
AR       ?= ar

# Our own code builds warning-free; these apply to it whatever the user sets.
WARNINGS   := -Wall -Wextra -Werror -Wshadow -Wconversion -Wno-sign-conversion
# The library's rules (lib/README.md): no exceptions, no RTTI, no static
# initialisation guards, no errno from maths so sqrt is an instruction.
# -ftree-vectorize: GCC's -O2 leaves the SSD kernel scalar, 5.6x slower
# (make bench); vectorising never reassociates float arithmetic.
LIB_FLAGS  := -std=c++20 -fno-exceptions -fno-rtti -fno-threadsafe-statics \
              -fno-math-errno -fvisibility=hidden -fPIC -ftree-vectorize
C_STD      := -std=c99

# MODE=fixed builds the Q16.16 library (EVOREG_FIXED_POINT): no floating
# point, symbols evoreg_q16_*, archive libevoreg-q16.a, in build/fixed.
## MODE        float (default) or fixed: the Q16.16 build, in BUILD_ROOT/fixed
## BUILD_ROOT  where every build goes (build); make clean removes it
## DEPS        yes (default): check the goal's packages first (need_packages); no: skip
MODE       ?= float
BUILD_ROOT ?= build
DEPS       ?= yes
# Recursive makes: the packages were checked once, by the top-level make.
SUBMAKE_FLAGS := --no-print-directory DEPS=no
# Every object's dependency file (-include'd below): a header's change
# rebuilds exactly the objects that include it.
DEPFLAGS   := -MMD -MP
ifeq ($(MODE),fixed)
# The exported names, and the C++ namespace's mangled prefix, of the mode.
SYMBOL_PREFIX    := evoreg_q16_
OTHER_PREFIX     := evoreg_q16_never_
NAMESPACE        := evoreg_q16
NAMESPACE_PREFIX := _ZZ?(N|NK|L)?10evoreg_q16
PC_NAME          := evoreg-q16
PC_CFLAGS        := -DEVOREG_FIXED_POINT
BUILD      := $(BUILD_ROOT)/fixed
# The internal C++ namespace is renamed too, so that a program may link
# both archives (the parity test does) without clashing.
MODE_FLAGS := -DEVOREG_FIXED_POINT -Devoreg=evoreg_q16
LIB_NAME   := libevoreg-q16
else
SYMBOL_PREFIX    := evoreg_
OTHER_PREFIX     := evoreg_q16_
NAMESPACE        := evoreg
NAMESPACE_PREFIX := _ZZ?(N|NK|L)?6evoreg
PC_NAME          := evoreg
PC_CFLAGS        :=
BUILD      := $(BUILD_ROOT)/host
MODE_FLAGS :=
LIB_NAME   := libevoreg
endif
FLOAT_LIB_A := $(BUILD_ROOT)/host/libevoreg.a
ifeq ($(V),1)
Q :=
else
Q := @
endif

include lib/sources.mk
LIB_OBJECTS := $(LIB_SOURCES:%.cpp=$(BUILD)/%.o)
LIB_A  := $(BUILD)/$(LIB_NAME).a
# The shared library as a distribution installs it: the file carries the
# version, the SONAME the major version, and the development name links to
# it, in the build tree as in the install, so that a program linked with
# -L$(BUILD) -l... runs against the tree.
SONAME      := $(LIB_NAME).so.$(MAJOR)
LIB_SO_FILE := $(LIB_NAME).so.$(VERSION)
LIB_SO      := $(BUILD)/$(LIB_NAME).so

TOOL_SOURCES := tools/main.c tools/cli.c tools/help.c tools/variants.c tools/options.c \
                tools/config_build.c tools/run_timer.c tools/cmd_register.c \
                tools/cmd_synth.c tools/cmd_bench.c tools/cmd_batch.c tools/bench.c \
                tools/image_io.c tools/image_check.c tools/image_check_png.c \
                tools/image_check_jpeg.c tools/image_check_bmp.c tools/image_check_pnm.c \
                tools/out_file.c tools/paper_case.c tools/distort.c tools/plot.c tools/raster.c \
                tools/font.c tools/outline.c tools/fft.c tools/score_map.c tools/score_map_draw.c \
                tools/pairs_file.c tools/json_line.c tools/ordered_pool.c
TOOL_OBJECTS := $(TOOL_SOURCES:%.c=$(BUILD)/%.o)
TOOL := $(BUILD)/evoreg

TEST_NAMES   := test_objective test_api test_exhaustive test_optimisers test_methods \
                test_tool_synth test_tool_cli test_budget test_search test_auto test_hostile \
                test_tool_image test_workspace_limit test_evaluation_memo test_certify \
                test_config_size test_grid_walk test_arena test_run test_verdict test_box_filter \
                test_kernels test_zero_mean test_instances test_mask test_turn test_turned_proof test_turned_walk test_polish \
                test_tool_score_map \
                test_tool_batch
TEST_SUPPORT := tests/support.c
TEST_BINS    := $(TEST_NAMES:%=$(BUILD)/tests/%)
BENCH := $(BUILD)/tests/bench_objective

PKG_CFLAGS := -I/usr/include/stb
# -pthread: batch's worker threads (tools/ordered_pool.c); the tool's tests link its objects.
TOOL_LIBS  := -lstb -lm -pthread
TEST_LIBS  := -lcmocka -lstb -lm -pthread

# Debian packages each goal needs, each =what off Debian shows it is there
# (mk/need_packages.sh); the DEPS step at the end of this file.
PACKAGES_TOOL := libstb-dev=header:stb_image.h
PACKAGES_TEST := libcmocka-dev=header:cmocka.h $(PACKAGES_TOOL) libxml2-utils=cmd:xmllint pkgconf=cmd:pkg-config
# make check-install (and make test, which runs it) builds a CMake project too.
PACKAGES_CHECK_INSTALL := cmake=cmd:cmake

.PHONY: check-mode-mismatch all lib lib-static tools test demo bench bench-instructions bench-exhaustive sanitize coverage size install clean help \
        deps deps-tool deps-test deps-coverage deps-check-install check-symbols check-layers check-help

ifeq ($(MODE),fixed)
all: lib ## Build the library (static and shared) and the tool (MODE=fixed: the library; the tool is float)
else
all: lib tools
endif

help: ## List the targets and the variables read from the command line
	@awk -f mk/help.awk $(MAKEFILE_LIST)

# Phony targets that are no user's: make check-help needs no help line for them.
HELP_INTERNAL := FORCE FORCE_PORT install-always

check-help: ## Check that make help names every target and every command-line variable of the Makefiles
	$(Q)sh mk/check_help.sh $(MAKE)

lib: $(LIB_A) $(LIB_SO) ## Build libevoreg.a and libevoreg.so (MODE=fixed: libevoreg-q16.*)

lib-static: $(LIB_A) ## Build only the static library

tools: $(TOOL) ## Build the evoreg host tool

$(BUILD)/lib/%.o: lib/%.cpp
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $<")
	$(Q)$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(LIB_FLAGS) $(MODE_FLAGS) $(WARNINGS) $(DEPFLAGS) -c $< -o $@

$(LIB_A): $(LIB_OBJECTS)
	@$(if $(Q),echo "  AR      $@")
	$(Q)rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/$(LIB_SO_FILE): $(LIB_OBJECTS)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CXXFLAGS) $(LDFLAGS) -shared -Wl,-soname,$(SONAME) $^ $(LDLIBS) -o $@

$(LIB_SO): $(BUILD)/$(LIB_SO_FILE)
	$(Q)ln -sf $(LIB_SO_FILE) $(BUILD)/$(SONAME) && ln -sf $(SONAME) $@

$(BUILD)/tools/%.o: tools/%.c
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CPPFLAGS) $(C_STD) $(CFLAGS) $(WARNINGS) $(PKG_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(TOOL): $(TOOL_OBJECTS) $(LIB_A)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TOOL_LIBS) $(LDLIBS) -o $@

$(BUILD)/tests/%.o: tests/%.c
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(MODE_FLAGS) $(WARNINGS) -Wno-conversion $(PKG_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/%.o: tests/%.cpp
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $<")
	$(Q)$(CXX) -std=c++20 $(CXXFLAGS) $(MODE_FLAGS) $(WARNINGS) -Wno-conversion $(PKG_CFLAGS) $(DEPFLAGS) -c $< -o $@

# The on-target tests, built for the host against the fixed library: the
# same source and stored values as on the boards (make port-test).
$(BUILD)/port/target_tests: port/tests/target_tests.cpp port/runner.cpp port/host_io.cpp \
		port/runner.h $(LIB_A)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $@")
	$(Q)$(CXX) -std=c++20 $(CXXFLAGS) $(MODE_FLAGS) $(WARNINGS) port/tests/target_tests.cpp \
	  port/runner.cpp port/host_io.cpp $(LIB_A) -o $@

# The parity test runs one registration source compiled in each mode, side
# by side: the mode-tagged symbols let both archives link into one program.
$(BUILD)/tests/parity_run_float.o: tests/parity_run.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) -Wno-conversion -DPARITY_RUN=parity_run_float $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/parity_run_fixed.o: tests/parity_run.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) -Wno-conversion -DEVOREG_FIXED_POINT -DPARITY_RUN=parity_run_fixed $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/test_parity.o: tests/test_parity.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) -Wno-conversion $(PKG_CFLAGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/test_parity: $(BUILD)/tests/test_parity.o $(BUILD)/tests/parity_run_float.o \
		$(BUILD)/tests/parity_run_fixed.o $(BUILD)/tests/support_float.o $(LIB_A) $(FLOAT_LIB_A)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TEST_LIBS) -o $@

$(BUILD)/tests/support_float.o: tests/support.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) -Wno-conversion $(PKG_CFLAGS) $(DEPFLAGS) -c $< -o $@

ifeq ($(MODE),fixed)
$(FLOAT_LIB_A): FORCE
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) MODE=float lib-static
FORCE:
endif

$(BENCH): $(BUILD)/tests/bench_objective.o $(LIB_A)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TEST_LIBS) -o $@

# The budget test links the library built with a pixel-counting hook in its
# SSD kernels (EVOREG_PIXEL_HOOK), to count the work the run does not see.
HOOKED_OBJECTS := $(LIB_SOURCES:%.cpp=$(BUILD)/hooked/%.o)
$(BUILD)/hooked/lib/%.o: lib/%.cpp
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $< (hooked)")
	$(Q)$(CXX) $(CXXFLAGS) $(LIB_FLAGS) $(MODE_FLAGS) -DEVOREG_PIXEL_HOOK $(WARNINGS) $(DEPFLAGS) -c $< -o $@

$(BUILD)/tests/test_budget: $(BUILD)/tests/test_budget.o $(BUILD)/tests/support.o $(HOOKED_OBJECTS)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TEST_LIBS) -o $@

# The tool's tests link its objects (all but main) and run the tool itself
# (a static pattern rule: an implicit one lost to the rule below while
# tool_support.o did not exist yet); test_tool_batch runs it through the harness
# tests/tool_test.c.
$(BUILD)/tests/test_tool_batch: $(BUILD)/tests/tool_test.o
TOOL_TEST_BINS := $(filter $(BUILD)/tests/test_tool_%,$(TEST_BINS))
$(TOOL_TEST_BINS): $(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/tests/support.o \
                           $(BUILD)/tests/tool_support.o \
                           $(filter-out $(BUILD)/tools/main.o,$(TOOL_OBJECTS)) $(LIB_A) | $(TOOL)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $(filter-out $(TOOL),$^) $(TEST_LIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/tests/support.o $(LIB_A)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TEST_LIBS) -o $@

# A library object that needs the heap, exceptions or RTTI fails the build;
# so does a symbol without the mode's prefix (names beginning "__" are the
# compiler's and sanitizers' own).
# The namespace's names include its local entities (_ZZN6evoreg...: the
# lambdas of its inline functions, which -O0 emits out of line). A
# --coverage build (make coverage) may also define what gcov brings: the
# shared library carries libgcov, which exports mangle_path besides its
# __gcov_* names.
ifneq ($(filter --coverage,$(CXXFLAGS)),)
SYMBOLS_ALLOWED := |mangle_path
else
SYMBOLS_ALLOWED :=
endif
check-symbols: $(LIB_A) $(LIB_SO) ## Check the archive for heap, exception or RTTI symbols, and every symbol for the mode's prefix
	@bad=$$(nm -C -u $(LIB_A) | awk '{print $$2}' | \
	  grep -E '^(malloc|calloc|realloc|free|operator new|operator delete|__cxa_|__gxx_personality|_Unwind_|typeinfo)' | sort -u); \
	if [ -n "$$bad" ]; then echo "libevoreg.a needs forbidden symbols: $$bad" >&2; exit 1; fi; \
	echo "  CHECK   $(LIB_A): no heap, exception or RTTI symbols"
	@bad=$$(nm -g --defined-only $(LIB_A) | awk 'NF == 3 {print $$3}' | \
	  { grep -Ev '^($(SYMBOL_PREFIX)[a-z0-9_]+|$(NAMESPACE_PREFIX).*|__.*$(SYMBOLS_ALLOWED))$$' || true; } | sort -u; \
	  nm -g --defined-only $(LIB_A) | awk 'NF == 3 {print $$3}' | { grep -E '^$(OTHER_PREFIX)' || true; }); \
	if [ -n "$$bad" ]; then echo "$(LIB_A) defines symbols without the mode's prefix: $$bad" >&2; exit 1; fi; \
	bad=$$(nm -D --defined-only $(LIB_SO) | awk 'NF == 3 && $$2 != "A" {print $$3}' | \
	  { grep -Ev '^($(SYMBOL_PREFIX)[a-z0-9_]+|__.*$(SYMBOLS_ALLOWED))$$' || true; } | sort -u; \
	  nm -D --defined-only $(LIB_SO) | awk 'NF == 3 {print $$3}' | { grep -E '^$(OTHER_PREFIX)' || true; }); \
	if [ -n "$$bad" ]; then echo "$(LIB_SO) exports symbols without the mode's prefix: $$bad" >&2; exit 1; fi; \
	echo "  CHECK   every symbol $(SYMBOL_PREFIX)*, or in the $(NAMESPACE) namespace; the shared library exports only $(SYMBOL_PREFIX)*"

# An include across the layers of lib/README.md fails the build.
check-layers: ## Check that every lib/ file includes only from its own layer and those below it
	$(Q)sh lib/check_layers.sh

# The fixed build runs the suites written for both modes, and the parity
# test against the float build.
FIXED_TEST_NAMES := test_numeric test_objective test_api test_exhaustive test_budget test_auto test_parity \
                    test_hostile test_workspace_limit test_evaluation_memo test_certify \
                    test_config_size test_grid_walk test_arena test_run test_verdict test_box_filter \
                    test_kernels test_zero_mean test_instances test_mask test_turn test_turned_proof test_turned_walk \
                    test_polish
ifeq ($(MODE),fixed)
RUN_TESTS := $(FIXED_TEST_NAMES:%=$(BUILD)/tests/%) $(BUILD)/port/target_tests
else
RUN_TESTS := $(TEST_BINS)
endif

test: check-help check-layers check-symbols $(RUN_TESTS) ## Build and run the CMocka tests, float build then fixed
	@set -e; for t in $(abspath $(RUN_TESTS)); do echo "  RUN     $${t#$(CURDIR)/}"; (cd tests && $$t); done
ifneq ($(MODE),fixed)
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) MODE=fixed test
ifneq ($(EXTRA_TESTS),no)
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) check-install
endif
	@echo "  PASSED  make test: $(words $(TEST_BINS)) float suites, $(words $(FIXED_TEST_NAMES)) fixed suites and the on-target tests;" \
	  "make help, layers, symbols, mode mismatch$(if $(filter no,$(EXTRA_TESTS)),, and the Python tests and the install check) passed"
else
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) MODE=fixed check-mode-mismatch
endif

# A caller built for one mode must not link with the other mode's archive.
check-mode-mismatch: $(LIB_A) $(FLOAT_LIB_A) ## Check that a caller of one mode fails to link with the other mode's archive
	@mkdir -p $(BUILD)/tests
	@if $(CC) $(C_STD) $(CFLAGS) $(LDFLAGS) tests/mode_mismatch.c $(LIB_A) -lm -o $(BUILD)/tests/mismatch 2>/dev/null; then \
	  echo "a float caller linked with $(LIB_A)" >&2; exit 1; fi
	@if $(CC) $(C_STD) $(CFLAGS) $(LDFLAGS) -DEVOREG_FIXED_POINT tests/mode_mismatch.c $(FLOAT_LIB_A) -lm -o $(BUILD)/tests/mismatch 2>/dev/null; then \
	  echo "a fixed caller linked with $(FLOAT_LIB_A)" >&2; exit 1; fi
	@$(CC) $(C_STD) $(CFLAGS) $(LDFLAGS) -DEVOREG_FIXED_POINT tests/mode_mismatch.c $(LIB_A) -o $(BUILD)/tests/mismatch
	@echo "  CHECK   mixed modes fail to link; matched modes link"

demo: $(TOOL) ## The paper's benchmark on the bundled astronaut image, 10 runs, with its plot
	$(Q)$(TOOL) bench --paper-case tests/data/astronaut.png --runs 10 --png $(BUILD)/demo.png
	@echo "plot: $(BUILD)/demo.png"

bench: $(BENCH) ## Time the objective (median ns per evaluation and per pixel); instructions with callgrind
	$(Q)$(BENCH) tests/data/astronaut.png
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) bench-instructions
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) MODE=fixed bench-instructions

# Instructions per cached evaluation at the paper truth (85x69 footprint):
# callgrind over 1000 calls of evaluate_many(), repeatable on a noisy machine.
bench-instructions: $(BENCH) ## Instructions per cached evaluation at the paper truth (callgrind), this MODE only
	@n=$$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='evaluate_many*' \
	    $(BENCH) tests/data/astronaut.png --count 1000 2>&1 | awk '/Collected/{print $$4}'); \
	  echo "$(MODE) build, host: $$n instructions / 1000 evaluations = $$((n / 1000)) per evaluation," \
	    "$$(awk -v n=$$n 'BEGIN{printf "%.2f", n / 1000 / (85 * 69)}') per footprint pixel"

bench-exhaustive: $(BENCH) ## Cost of the exact exhaustive over the paper case's full bounds (--plain: without its bound)
	$(Q)$(BENCH) tests/data/astronaut.png --exhaustive

sanitize: ## Run the tests under AddressSanitizer and UndefinedBehaviorSanitizer
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) test BUILD_ROOT=$(BUILD_ROOT)/sanitize EXTRA_TESTS=no \
	  CFLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
	  CXXFLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -DEVOREG_CHECKED" \
	  LDFLAGS="-fsanitize=address,undefined"

# Coverage: the suites of make test (float, then fixed with the parity and
# on-target tests, the tool's tests) built -O0 --coverage in their own
# BUILD_ROOT, each run's counts afresh; gcovr then sums lib/ per build (a
# build dir holds every object that compiled lib/: the archive's, the
# budget test's hooked copy, the tests' use of lib/ headers) and tools/.
# Branches exclude those GCC adds for exceptions and those on lines with no
# source code of their own (gcovr's two options below).
COVERAGE_ROOT  := $(BUILD_ROOT)/coverage
COVERAGE_FLAGS := -O0 -g --coverage
GCOVR_FLAGS    := --root . --exclude-throw-branches --exclude-unreachable-branches
PACKAGES_COVERAGE := gcovr=cmd:gcovr

coverage: ## Line and branch coverage by the tests of lib/ (float, fixed) and tools/ (gcovr); reports in BUILD_ROOT/coverage/report
	$(Q)find $(COVERAGE_ROOT) -name '*.gcda' -delete 2>/dev/null || true
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) test BUILD_ROOT=$(COVERAGE_ROOT) EXTRA_TESTS=no \
	  CFLAGS="$(COVERAGE_FLAGS)" CXXFLAGS="$(COVERAGE_FLAGS)" LDFLAGS="--coverage"
	$(Q)rm -rf $(COVERAGE_ROOT)/report && mkdir -p $(COVERAGE_ROOT)/report/lib-float $(COVERAGE_ROOT)/report/lib-fixed $(COVERAGE_ROOT)/report/tools
	$(Q)set -e; for set in lib-float:lib/:host lib-fixed:lib/:fixed tools:tools/:host; do \
	  IFS=: read name filter dir <<< "$$set"; \
	  gcovr $(GCOVR_FLAGS) --filter '$(CURDIR)/'$$filter --csv $(COVERAGE_ROOT)/report/$$name.csv \
	    --html-details $(COVERAGE_ROOT)/report/$$name/index.html $(COVERAGE_ROOT)/$$dir; \
	done
	$(Q)awk -f mk/coverage_table.awk $(COVERAGE_ROOT)/report/lib-float.csv $(COVERAGE_ROOT)/report/lib-fixed.csv \
	  $(COVERAGE_ROOT)/report/tools.csv | tee $(COVERAGE_ROOT)/report/summary.txt
	@echo "  REPORT  $(COVERAGE_ROOT)/report/summary.txt; line by line: $(COVERAGE_ROOT)/report/{lib-float,lib-fixed,tools}/index.html"

size: $(LIB_A) ## Print the size of each library object
	$(Q)size -t $(LIB_A)

# Install names are the mode's own (libevoreg* / libevoreg-q16*,
# evoreg.pc / evoreg-q16.pc), so both modes install side by side; the
# header, the specification and the CMake package (one config for both
# modes: it looks for each mode's libraries beside it) are the same files,
# and the tool, the man page and the demo's images come with the float
# build.
PC_FILE      := $(BUILD)/$(PC_NAME).pc
MAN_PAGE     := $(BUILD)/evoreg.1
## DATADIR     where make install puts the demo's images (PREFIX/share/evoreg)
DATADIR      ?= $(PREFIX)/share/evoreg
## DOCDIR      where make install puts the specification, doc/spec.md (PREFIX/share/doc/evoreg)
DOCDIR       ?= $(PREFIX)/share/doc/evoreg
INSTALL_TOOL := $(BUILD)/install/evoreg
DATA_FILES   := tests/data/astronaut.png tests/data/camera.png tests/data/coins.png \
                tests/data/text.png tests/data/PROVENANCE.md
CMAKE_FILES  := $(BUILD)/cmake/evoregConfig.cmake $(BUILD)/cmake/evoregConfigVersion.cmake
# The pointer size the libraries are built for, which the CMake package's
# version file checks (evaluated only when that file is made).
POINTER_BYTES = $(shell printf '__SIZEOF_POINTER__\n' | $(CC) $(CPPFLAGS) $(CFLAGS) -E -P -x c -)

.PHONY: install-always check-install
install-always: ;
$(PC_FILE): lib/evoreg.pc.in include/evoreg.h install-always
	@mkdir -p $(@D)
	$(Q)sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@NAME@|$(PC_NAME)|' -e 's|@MODE@|$(MODE)|' \
	  -e 's|@VERSION@|$(VERSION)|' -e 's|@LIB@|$(patsubst lib%,%,$(LIB_NAME))|' \
	  -e 's|@CFLAGS@|$(if $(PC_CFLAGS), $(PC_CFLAGS))|' $< > $@

$(BUILD)/cmake/%.cmake: cmake/%.cmake.in include/evoreg.h
	@mkdir -p $(@D)
	$(Q)sed -e 's|@VERSION@|$(VERSION)|g' -e 's|@MAJOR@|$(MAJOR)|g' \
	  -e 's|@SIZEOF_VOID_P@|$(POINTER_BYTES)|g' $< > $@

$(MAN_PAGE): tools/evoreg.1.md tools/md2man.awk include/evoreg.h
	@mkdir -p $(@D)
	$(Q)awk -v date="$$(date -u -r tools/evoreg.1.md +%Y-%m-%d)" -v version=$(VERSION) \
	  -f tools/md2man.awk $< > $@

# The installed tool finds the demo's images in DATADIR: only cmd_bench.o
# differs from the tree's, rebuilt at each install since PREFIX may change.
$(BUILD)/install/cmd_bench.o: tools/cmd_bench.c install-always
	@mkdir -p $(@D)
	$(Q)$(CC) $(CPPFLAGS) $(C_STD) $(CFLAGS) $(WARNINGS) $(PKG_CFLAGS) \
	  -DEVOREG_DATA_DIR='"$(DATADIR)"' $(DEPFLAGS) -c $< -o $@
$(INSTALL_TOOL): $(filter-out $(BUILD)/tools/cmd_bench.o,$(TOOL_OBJECTS)) \
		$(BUILD)/install/cmd_bench.o $(LIB_A)
	$(Q)$(CXX) $(CXXFLAGS) $(LDFLAGS) $^ $(TOOL_LIBS) $(LDLIBS) -o $@

install: lib $(PC_FILE) $(CMAKE_FILES) $(if $(filter fixed,$(MODE)),,$(INSTALL_TOOL) $(MAN_PAGE)) ## Install header, libraries, pkg-config file, CMake package, specification, and (float) tool, man page and demo images under $(DESTDIR)$(PREFIX)
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	  $(DESTDIR)$(PREFIX)/lib/cmake/evoreg $(DESTDIR)$(DOCDIR)
	install -m 644 include/evoreg.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(BUILD)/$(LIB_SO_FILE) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(LIB_SO_FILE) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/$(LIB_NAME).so
	install -m 644 $(PC_FILE) $(DESTDIR)$(PREFIX)/lib/pkgconfig/
	install -m 644 $(CMAKE_FILES) $(DESTDIR)$(PREFIX)/lib/cmake/evoreg/
	install -m 644 doc/spec.md $(DESTDIR)$(DOCDIR)/
ifneq ($(MODE),fixed)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 $(DESTDIR)$(DATADIR)
	install -m 755 $(INSTALL_TOOL) $(DESTDIR)$(PREFIX)/bin/evoreg
	install -m 644 $(MAN_PAGE) $(DESTDIR)$(PREFIX)/share/man/man1/
	install -m 644 $(DATA_FILES) $(DESTDIR)$(DATADIR)/
endif

# Both modes installed side by side into a temporary prefix, then:
# - a user's program built against each with pkg-config and run, shared
#   (the stable API; found by LD_LIBRARY_PATH, and by an rpath as the
#   README says) and static (the header's static-linking section), the
#   static one linked with -nodefaultlibs and libc and libgcc alone: the
#   .pc's empty Libs.private is right, no libstdc++ or libm needed;
# - the README's C example compiled in each mode, warnings as errors (its
#   printf's formats), and run;
# - the installed tool run from /, and what is installed naming installed
#   things: --help and the man page `man evoreg`, not a source path, and
#   no URL in the .pc files (evoreg has none);
# - the prefix moved whole, and a CMake project (cmake/check) built against
#   its package, every imported target of each mode, and run; the default
#   target shared, static with evoreg_USE_STATIC_LIBS; a later major
#   version asked for refused.
CHECK_PROGRAM := tests/install_check.c
check-install: ## Install both modes into a temporary prefix; build and run programs against each by pkg-config and by CMake, and the README's example
	@command -v cmake > /dev/null || { echo "make check-install needs cmake, not on PATH: install it" \
	  "(Debian: sudo apt-get install -y --no-install-recommends cmake; as root, make deps-check-install)" >&2; exit 1; }
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; prefix=$$tmp/prefix; \
	$(MAKE) $(SUBMAKE_FLAGS) -s MODE=float install PREFIX=$$prefix > /dev/null; \
	$(MAKE) $(SUBMAKE_FLAGS) -s MODE=fixed install PREFIX=$$prefix > /dev/null; \
	export PKG_CONFIG_PATH=$$prefix/lib/pkgconfig; \
	awk -f tests/readme_example.awk README.md > $$tmp/readme_example.c; \
	for pc in evoreg evoreg-q16; do \
	  $(CC) $(C_STD) -Wall -Werror $(CHECK_PROGRAM) $$(pkg-config --cflags --libs $$pc) -o $$tmp/shared-$$pc; \
	  LD_LIBRARY_PATH=$$prefix/lib $$tmp/shared-$$pc > /dev/null; \
	  $(CC) $(C_STD) -Wall -Werror $(CHECK_PROGRAM) $$(pkg-config --cflags --libs $$pc) \
	    -Wl,-rpath,$$(pkg-config --variable=libdir $$pc) -o $$tmp/rpath-$$pc; \
	  env -u LD_LIBRARY_PATH $$tmp/rpath-$$pc > /dev/null; \
	  $(CC) $(C_STD) -Wall -Werror -DEVOREG_STATIC_LINKING_ONLY $(CHECK_PROGRAM) $$(pkg-config --cflags $$pc) \
	    -nodefaultlibs -Wl,-Bstatic $$(pkg-config --libs --static $$pc) -Wl,-Bdynamic -lc -lgcc -o $$tmp/static-$$pc; \
	  if readelf -d $$tmp/static-$$pc | grep -q 'libevoreg'; then echo "static-$$pc needs a shared libevoreg" >&2; exit 1; fi; \
	  $$tmp/static-$$pc > /dev/null; \
	  $(CC) $(C_STD) -Wall -Wextra -Werror $$tmp/readme_example.c tests/readme_example_main.c $$(pkg-config --cflags $$pc) \
	    -Wl,-Bstatic $$(pkg-config --libs --static $$pc) -Wl,-Bdynamic -o $$tmp/readme-$$pc; \
	  $$tmp/readme-$$pc > $$tmp/readme-$$pc.out; \
	  grep -qE '^x=109 y=117 footprint 85x69 error=[0-9]+\.[0-9]{2} score (0|1)\.[0-9]{3} ' $$tmp/readme-$$pc.out || \
	    { echo "the README's example, $$pc: $$(cat $$tmp/readme-$$pc.out)" >&2; exit 1; }; \
	done; \
	(cd / && $$prefix/bin/evoreg --version > /dev/null && $$prefix/bin/evoreg register $$prefix/share/evoreg/astronaut.png \
	  $$prefix/share/evoreg/astronaut.png --accept-unreliable > /dev/null); \
	grep -q '^\.TH EVOREG 1' $$prefix/share/man/man1/evoreg.1; \
	$$prefix/bin/evoreg --help | grep -q 'man evoreg'; \
	grep -q 'man evoreg' $$prefix/share/man/man1/evoreg.1; \
	if grep -n 'evoreg\.1\.md' $$prefix/share/man/man1/evoreg.1 || $$prefix/bin/evoreg --help | grep 'evoreg\.1\.md'; then \
	  echo "the installed manual or --help names the manual's source" >&2; exit 1; fi; \
	if grep -n '^URL' $$prefix/lib/pkgconfig/*.pc; then echo "a .pc file names a URL" >&2; exit 1; fi; \
	test -f $$prefix/share/doc/evoreg/spec.md; \
	mv $$prefix $$tmp/moved; \
	for kind in default static; do \
	  CC='$(CC)' cmake -S cmake/check -B $$tmp/cmake-$$kind -DCMAKE_PREFIX_PATH=$$tmp/moved \
	    -DEVOREG_CHECK_SOURCE=$(CURDIR)/$(CHECK_PROGRAM) $$([ $$kind = static ] && echo -Devoreg_USE_STATIC_LIBS=ON) \
	    > $$tmp/cmake-$$kind.log 2>&1 || { cat $$tmp/cmake-$$kind.log >&2; exit 1; }; \
	  cmake --build $$tmp/cmake-$$kind >> $$tmp/cmake-$$kind.log 2>&1 || { cat $$tmp/cmake-$$kind.log >&2; exit 1; }; \
	  for t in evoreg evoreg-shared evoreg-static evoreg-q16 evoreg-q16-shared evoreg-q16-static; do \
	    program=$$tmp/cmake-$$kind/check-$$t; env -u LD_LIBRARY_PATH $$program > /dev/null; \
	    case $$kind/$$t in *-static|static/evoreg|static/evoreg-q16) want=no;; *) want=yes;; esac; \
	    if readelf -d $$program | grep -q 'NEEDED.*libevoreg'; then has=yes; else has=no; fi; \
	    [ $$has = $$want ] || { echo "cmake: check-$$t ($$kind) links a shared libevoreg: $$has, expected $$want" >&2; exit 1; }; \
	  done; \
	done; \
	if CC='$(CC)' cmake -S cmake/check -B $$tmp/cmake-later -DCMAKE_PREFIX_PATH=$$tmp/moved \
	    -DEVOREG_CHECK_SOURCE=$(CURDIR)/$(CHECK_PROGRAM) -DEVOREG_CHECK_VERSION=$$(($(MAJOR) + 1)).0 > $$tmp/cmake-later.log 2>&1; then \
	  echo "cmake: find_package(evoreg $$(($(MAJOR) + 1)).0) accepted version $(VERSION)" >&2; exit 1; fi; \
	tr -s ' \n' '  ' < $$tmp/cmake-later.log | grep -q 'compatible with requested version' || \
	  { cat $$tmp/cmake-later.log >&2; exit 1; }; \
	echo "  CHECK   both modes installed side by side; pkg-config programs, shared and static (libc and libgcc alone)," \
	  "and the README's example run; the tool runs from / and names man evoreg; the CMake package, moved, builds and runs every target"

clean: ## Remove every build: BUILD_ROOT
	rm -rf $(BUILD_ROOT)

# Objects are precious to the static pattern: keep intermediate test objects.
.SECONDARY:

# The dependency files that the objects built so far left (DEPFLAGS): each
# object depends on the headers it included last time it was compiled.
-include $(shell find $(BUILD) $(BUILD_ROOT)/port $(BUILD_ROOT)/fuzz -name '*.d' 2>/dev/null)

include port/port.mk

include tests/bench.mk
# The user's-case benchmark is built with the tests (not run: it asserts nothing), so that it
# keeps compiling against the header.
test: $(BENCH_USER)

include fuzz/fuzz.mk

include python/python.mk
# The Python tests run once per make test (the binding is the float build's).
# The sanitizer build skips them and the install check (EXTRA_TESTS=no): an
# ASan library loads into neither python3 nor an uninstrumented program.
## EXTRA_TESTS yes (default): make test runs the Python tests and the install check too; no: not
EXTRA_TESTS ?= yes
ifeq ($(MODE)$(EXTRA_TESTS),floatyes)
test: python-test
endif

# The DEPS step: the packages of the goals on the command line (`all` when
# none), checked once, before any rule runs, by mk/need_packages.sh: on
# Debian, missing packages are installed with apt-get as root, or the build
# stops with the exact command; off Debian it looks for the headers and
# tools themselves. Recursive makes get DEPS=no (SUBMAKE_FLAGS).
DEPS_GOALS_TOOL   := all tools demo install bench-user bench-kinds test python-test sanitize coverage check-install \
                     port-test port-bench fuzz fuzz-build fuzz-replay deps deps-tool
DEPS_GOALS_TEST   := test sanitize coverage check-install bench bench-instructions bench-exhaustive deps deps-test
DEPS_GOALS_PYTHON := $(if $(filter floatyes,$(MODE)$(EXTRA_TESTS)),test) python-test deps deps-python
DEPS_GOALS_PORT   := port port-test port-bench deps deps-port
DEPS_GOALS_FUZZ   := fuzz fuzz-build fuzz-replay deps deps-fuzz
DEPS_GOALS_COVERAGE := coverage deps deps-coverage
DEPS_GOALS_CHECK_INSTALL := $(if $(filter floatyes,$(MODE)$(EXTRA_TESTS)),test) check-install deps deps-check-install
ifeq ($(DEPS),yes)
DEPS_NEEDED := $(sort $(foreach g,TOOL TEST PYTHON PORT FUZZ COVERAGE CHECK_INSTALL,$(if $(filter $(DEPS_GOALS_$(g)),$(or $(MAKECMDGOALS),all)),$(PACKAGES_$(g)))))
ifneq ($(DEPS_NEEDED),)
ifneq ($(shell CC='$(CC)' PKG_CFLAGS='$(PKG_CFLAGS)' PYTHON='$(PYTHON_FOR_TESTS)' FUZZ_CC='$(FUZZ_CC)' \
               sh mk/need_packages.sh $(DEPS_NEEDED) && echo ok),ok)
$(error the packages above are needed for: $(or $(MAKECMDGOALS),all))
endif
endif
endif

deps: ## Install (as root) or name the packages of every goal: deps-tool, deps-test, deps-python, deps-port, deps-fuzz, deps-coverage, deps-check-install
deps-tool: ## The tool's packages (libstb-dev)
deps-test: ## The tests' packages (libcmocka-dev, libstb-dev, libxml2-utils, pkgconf)
deps-coverage: ## make coverage's own package (gcovr)
deps-check-install: ## make check-install's own package (cmake), which make test needs too
deps deps-tool deps-test deps-python deps-port deps-fuzz deps-coverage deps-check-install:
	@echo "  DEPS    $(if $(filter yes,$(DEPS)),the packages of $@ are installed,DEPS=$(DEPS): not checked)"

