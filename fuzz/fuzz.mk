# make fuzz: libFuzzer targets built with clang, each run for FUZZ_SECONDS
# (fuzz/README.md). Included by the top-level Makefile; uses its
# LIB_SOURCES, LIB_FLAGS, WARNINGS, C_STD, AR, Q and need_packages.

## FUZZ_SECONDS  seconds each fuzz target runs in make fuzz (60)
## FUZZ_CC       the fuzzers' C compiler (clang)
## FUZZ_CXX      the fuzzers' C++ compiler (clang++)
## FUZZ_CFLAGS   extra defines for the register fuzzers, e.g. a FUZZ_AVOID_* switch (rebuild with -B)
FUZZ_CC      ?= clang
FUZZ_CXX     ?= clang++
FUZZ_SECONDS ?= 60
FUZZ_ROOT    := $(BUILD_ROOT)/fuzz
# Debian's clang; libFuzzer's runtime (libclang_rt.fuzzer) is in the
# compiler-rt package, only recommended by clang, and need_packages
# installs without recommends.
PACKAGES_FUZZ := clang=cmd:clang libclang-rt-14-dev=fuzzer

FUZZ_OPT := -O1 -g -fno-omit-frame-pointer
# Every sanitizer report aborts, so that libFuzzer counts it as a crash.
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
# Extra defines for the two register targets, e.g. a FUZZ_AVOID_* switch
# that steps around a known library bug (README); rebuild with -B.
FUZZ_CFLAGS ?=
# A unit slower than 10 s or a run above 2 GB is a finding too.
FUZZ_RUN_FLAGS := -rss_limit_mb=2048 -timeout=10 -print_final_stats=1

# The library in each mode, instrumented for coverage (fuzzer-no-link) and
# built with the Makefile's own flags, into its own directory.
FUZZ_MODE_FLAGS_float :=
FUZZ_MODE_FLAGS_fixed := -DEVOREG_FIXED_POINT -Devoreg=evoreg_q16

define fuzz_lib
FUZZ_LIB_$(1) := $(FUZZ_ROOT)/$(1)/libevoreg.a

$(FUZZ_ROOT)/$(1)/lib/%.o: lib/%.cpp
	@mkdir -p $$(@D)
	@$$(if $$(Q),echo "  CLANG++ $$< (fuzz, $(1))")
	$$(Q)$$(FUZZ_CXX) $$(FUZZ_OPT) $$(FUZZ_SAN) -fsanitize=fuzzer-no-link $$(LIB_FLAGS) \
	  $$(FUZZ_MODE_FLAGS_$(1)) $$(WARNINGS) $$(DEPFLAGS) -c $$< -o $$@

$(FUZZ_ROOT)/$(1)/libevoreg.a: $$(LIB_SOURCES:%.cpp=$(FUZZ_ROOT)/$(1)/%.o)
	$$(Q)rm -f $$@ && $$(AR) rcs $$@ $$^
endef
$(eval $(call fuzz_lib,float))
$(eval $(call fuzz_lib,fixed))

# One source, both modes: register, evaluate and the helpers.
$(FUZZ_ROOT)/fuzz_register: fuzz/fuzz_register.c $(FUZZ_LIB_float)
	@$(if $(Q),echo "  FUZZLD  $@")
	@mkdir -p $(@D)
	$(Q)$(FUZZ_CC) $(C_STD) $(FUZZ_OPT) $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(WARNINGS) \
	  -Wno-conversion $(FUZZ_CFLAGS) $(DEPFLAGS) -MF $@.d -MT $@ -c $< -o $@.o
	$(Q)$(FUZZ_CXX) $(FUZZ_OPT) $(FUZZ_SAN) -fsanitize=fuzzer $@.o $(FUZZ_LIB_float) -lm -o $@

$(FUZZ_ROOT)/fuzz_register_q16: fuzz/fuzz_register.c $(FUZZ_LIB_fixed)
	@$(if $(Q),echo "  FUZZLD  $@")
	@mkdir -p $(@D)
	$(Q)$(FUZZ_CC) $(C_STD) $(FUZZ_OPT) $(FUZZ_SAN) -fsanitize=fuzzer-no-link $(WARNINGS) \
	  -Wno-conversion $(FUZZ_MODE_FLAGS_fixed) $(FUZZ_CFLAGS) $(DEPFLAGS) -MF $@.d -MT $@ -c $< -o $@.o
	$(Q)$(FUZZ_CXX) $(FUZZ_OPT) $(FUZZ_SAN) -fsanitize=fuzzer $@.o $(FUZZ_LIB_fixed) -lm -o $@

# The tool's image loader, with stb's decoder compiled in (and instrumented)
# rather than Debian's prebuilt libstb. Built only once fuzz/fuzz_image.c
# exists. No -Werror here: stb's implementation is not warning-clean, and
# the tool's own sources are held warning-free by the main build.
FUZZ_IMAGE_SOURCES := fuzz/fuzz_image.c tools/image_io.c tools/image_check.c tools/image_check_png.c \
                      tools/image_check_jpeg.c tools/image_check_bmp.c tools/image_check_pnm.c tools/out_file.c \
                      fuzz/stb_image_impl.c
$(FUZZ_ROOT)/fuzz_image: $(FUZZ_IMAGE_SOURCES) $(wildcard tools/*.h) include/evoreg.h \
		$(FUZZ_LIB_float)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  FUZZLD  $@")
	$(Q)$(FUZZ_CXX) -x c $(C_STD) $(FUZZ_OPT) $(FUZZ_SAN) -fsanitize=fuzzer $(PKG_CFLAGS) \
	  $(FUZZ_IMAGE_SOURCES) -x none $(FUZZ_LIB_float) -lm -o $@

# target:seed-corpus pairs; the seeds are read, never written: new inputs
# go to $(FUZZ_ROOT)/corpus/<target>, crashes to $(FUZZ_ROOT)/artifacts/.
FUZZ_TARGETS := fuzz_register:register fuzz_register_q16:register \
                $(if $(wildcard fuzz/fuzz_image.c),fuzz_image:image)

.PHONY: fuzz fuzz-build fuzz-replay fuzz-seeds deps-fuzz

fuzz-build: ## Build the fuzz targets without running them
fuzz-build: $(foreach t,$(FUZZ_TARGETS),$(FUZZ_ROOT)/$(firstword $(subst :, ,$(t))))

# Each target in turn with libFuzzer's flags $(1); a crash, a leak, a slow
# unit or an invariant's abort() fails make with the log's tail.
define fuzz_run
	@set -e; for tc in $(FUZZ_TARGETS); do \
	  t=$${tc%%:*}; seeds=fuzz/corpus/$${tc#*:}; [ -d "$$seeds" ] || seeds=; \
	  mkdir -p $(FUZZ_ROOT)/corpus/$$t $(FUZZ_ROOT)/artifacts; \
	  echo "  FUZZ    $$t $(1) (log: $(FUZZ_ROOT)/$$t.log)"; \
	  if ! $(FUZZ_ROOT)/$$t $(1) $(FUZZ_RUN_FLAGS) \
	      -artifact_prefix=$(FUZZ_ROOT)/artifacts/$$t- $(FUZZ_ROOT)/corpus/$$t $$seeds \
	      > $(FUZZ_ROOT)/$$t.log 2>&1; then \
	    tail -n 40 $(FUZZ_ROOT)/$$t.log >&2; echo "$$t failed: see $(FUZZ_ROOT)/artifacts/" >&2; exit 1; \
	  fi; \
	  grep -E '^#[0-9]+[[:space:]]+DONE|^stat::(number_of_executed_units|slowest_unit_time_sec|peak_rss_mb)' \
	    $(FUZZ_ROOT)/$$t.log | sed 's/^/          /'; \
	done
endef

fuzz: fuzz-build ## Build the libFuzzer targets with clang and run each for FUZZ_SECONDS (60)
	$(if $(filter-out 0,$(FUZZ_SECONDS)),,$(error FUZZ_SECONDS=0 would fuzz forever))
	$(call fuzz_run,-max_total_time=$(FUZZ_SECONDS))

fuzz-replay: fuzz-build ## Run every fuzz target once over its seeds (and inputs found before)
	$(call fuzz_run,-runs=0)

# Rewrites fuzz/corpus/register/ from fuzz/seeds_register.c.
fuzz-seeds: ## Rewrite fuzz/corpus/register/ from fuzz/seeds_register.c
	@mkdir -p $(FUZZ_ROOT) fuzz/corpus/register
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) fuzz/seeds_register.c -o $(FUZZ_ROOT)/seeds_register
	$(Q)$(FUZZ_ROOT)/seeds_register fuzz/corpus/register

deps-fuzz: ## The fuzzers' packages (clang, libclang-rt-14-dev)
