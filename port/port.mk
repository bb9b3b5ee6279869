# The firmware port: the fixed-point library cross-built for Cortex-M with
# Debian's gcc-arm-none-eabi, its footprint and symbol checks, and the
# on-target tests under qemu-system-arm. Included by the top-level Makefile.

## PORT_CXX    the Cortex-M C++ cross compiler (arm-none-eabi-g++)
## PORT_CC     the Cortex-M C cross compiler (arm-none-eabi-gcc)
## PORT_AR     the cross archiver (arm-none-eabi-ar)
## PORT_NM     the cross nm (arm-none-eabi-nm)
## PORT_SIZE   the cross size (arm-none-eabi-size)
## PORT_QEMU   the emulator of make port-test (qemu-system-arm)
PORT_CXX    ?= arm-none-eabi-g++
PORT_AR     ?= arm-none-eabi-ar
PORT_NM     ?= arm-none-eabi-nm
PORT_SIZE   ?= arm-none-eabi-size
PORT_QEMU   ?= qemu-system-arm
PORT_CPUS   := cortex-m4 cortex-m0
PORT_BOARD_cortex-m4 := mps2-an386
PORT_BOARD_cortex-m0 := microbit
PACKAGES_PORT := gcc-arm-none-eabi=cmd:arm-none-eabi-gcc qemu-system-arm=cmd:qemu-system-arm

# Soft-float even on an M4F, so that any float operation would show up as
# an __aeabi_f*/d* call and fail the symbol check.
PORT_FLAGS := -mthumb -mfloat-abi=soft -Os -std=c++20 -ffreestanding -fno-exceptions -fno-rtti \
              -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections \
              -fstack-usage -DEVOREG_FIXED_POINT -Devoreg=evoreg_q16 $(WARNINGS)
# What the archive may need from outside: libgcc's integer helpers (the
# M0 has no count-leading-zeros instruction: __clzsi2, __ctzsi2) and the
# three memory functions.
PORT_ALLOWED := __aeabi_ldivmod __aeabi_uldivmod __aeabi_lmul __aeabi_idiv __aeabi_uidiv \
                __aeabi_idivmod __aeabi_uidivmod __aeabi_llsl __aeabi_llsr __aeabi_lasr \
                __clzsi2 __ctzsi2 \
                __gnu_thumb1_case_uqi __gnu_thumb1_case_sqi __gnu_thumb1_case_uhi \
                __gnu_thumb1_case_shi __gnu_thumb1_case_si memcpy memset memmove
# What the linked test image must not contain: heap, exceptions, libm,
# printf, soft-float.
PORT_DENIED := '^(malloc|free|calloc|realloc|abort|exit|atexit|(sqrt|sin|cos|tan|atan2|exp|log|pow|floor|ceil|fabs|lround|round)f?|v?s?n?printf|puts)$$|^(_Zn[wa]|_Zd[la]|__cxa_|__gxx_personality|_Unwind_|__aeabi_unwind|__aeabi_[fd]|__aeabi_u?[il]2[fd]|__aeabi_ul2[fd]|__(add|sub|mul|div|neg|fix|float|extend|trunc|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f)'

PORT_TARGET_SOURCES := port/target/startup.cpp port/target/semihost.cpp port/target/target_io.cpp \
                       port/runner.cpp

define port_cpu
PORT_DIR_$(1) := $(BUILD_ROOT)/port/$(1)
PORT_LIB_$(1) := $(BUILD_ROOT)/port/$(1)/libevoreg-q16.a
PORT_LIB_OBJECTS_$(1) := $$(LIB_SOURCES:%.cpp=$(BUILD_ROOT)/port/$(1)/%.o)
PORT_ELF_$(1) := $(BUILD_ROOT)/port/$(1)/target_tests.elf

$(BUILD_ROOT)/port/$(1)/%.o: %.cpp
	@mkdir -p $$(@D)
	@$$(if $$(Q),echo "  ARMCXX  $$< ($(1))")
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) \
	  $$(if $$(findstring startup,$$<),-fno-tree-loop-distribute-patterns) $$(DEPFLAGS) -c $$< -o $$@

# Re-archived every time, so that a deleted source leaves no stale object.
$$(PORT_LIB_$(1)): $$(PORT_LIB_OBJECTS_$(1)) FORCE_PORT
	$$(Q)rm -f $$@ && $$(PORT_AR) rcs $$@ $$(PORT_LIB_OBJECTS_$(1))

$$(PORT_ELF_$(1)): $$(PORT_TARGET_SOURCES:%.cpp=$(BUILD_ROOT)/port/$(1)/%.o) $(BUILD_ROOT)/port/$(1)/port/tests/target_tests.o $$(PORT_LIB_$(1))
	@$$(if $$(Q),echo "  ARMLD   $$@")
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) -nostdlib -T port/target/cm.ld -Wl,--gc-sections \
	  -Wl,--print-memory-usage $$^ -lgcc -o $$@ > $(BUILD_ROOT)/port/$(1)/memory.txt
endef
$(foreach cpu,$(PORT_CPUS),$(eval $(call port_cpu,$(cpu))))

# Link what you use (port/README.md): the library built with one method
# (-DEVOREG_METHODS=...) and a firmware calling it, per method and core, for
# the flash table of `make port`. Only the sources that name the method set
# differ from the whole library's objects; the rest are shared.
# Each with the paper's objective alone (-DEVOREG_OBJECTIVES), and auto with
# the zero-mean one alone (auto-zncc); none with the template mask
# (-DEVOREG_MASKS=0) or rotation (-DEVOREG_ROTATION=0).
PORT_METHODS := auto exhaustive simplex annealing genetic swarm auto-zncc
PORT_ENUM_auto := EVOREG_METHOD_AUTO
PORT_ENUM_auto-zncc := EVOREG_METHOD_AUTO
PORT_ENUM_exhaustive := EVOREG_METHOD_EXHAUSTIVE
PORT_ENUM_simplex := EVOREG_METHOD_SIMPLEX
PORT_ENUM_annealing := EVOREG_METHOD_ANNEALING
PORT_ENUM_genetic := EVOREG_METHOD_GENETIC
PORT_ENUM_swarm := EVOREG_METHOD_SWARM
PORT_OBJECTIVE = $(if $(filter %-zncc,$(1)),EVOREG_OBJECTIVE_ZNCC,EVOREG_OBJECTIVE_SSD)
# The sources that name a method or objective set, or ask the run's
# objective (whose code an SSD-only build leaves out), or read a
# footprint's mask rows (mask_row(): none without masks and rotation).
PORT_SET_SOURCES := $(shell grep -lE 'EVOREG_METHODS|method_built|default_method|objective_built|default_objective|objective_in_build|zero_mean|Error::|kMaskBuilt|masked|kRotationBuilt|kMaskedSumsBuilt|turns|mask_row' $(LIB_SOURCES))
PORT_LINK = $(PORT_CXX) -mcpu=$(1) $(PORT_FLAGS) -nostdlib -T port/target/cm.ld -Wl,--gc-sections

# $(1): core, $(2): method
define port_set
$(BUILD_ROOT)/port/$(1)/only-$(2)/%.o: %.cpp
	@mkdir -p $$(@D)
	@$$(if $$(Q),echo "  ARMCXX  $$< ($(1), $(2) only)")
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) -DEVOREG_METHODS=$$(PORT_ENUM_$(2)) \
	  -DEVOREG_OBJECTIVES=$$(call PORT_OBJECTIVE,$(2)) -DEVOREG_MASKS=0 -DEVOREG_ROTATION=0 $$(DEPFLAGS) -c $$< -o $$@

$(BUILD_ROOT)/port/$(1)/only-$(2)/libevoreg-q16.a: $$(filter-out $$(PORT_SET_SOURCES:%.cpp=$(BUILD_ROOT)/port/$(1)/%.o),$$(PORT_LIB_OBJECTS_$(1))) \
		$$(PORT_SET_SOURCES:%.cpp=$(BUILD_ROOT)/port/$(1)/only-$(2)/%.o) FORCE_PORT
	$$(Q)rm -f $$@ && $$(PORT_AR) rcs $$@ $$(filter %.o,$$^)

$(BUILD_ROOT)/port/$(1)/only-$(2)/flash_probe.o: port/tests/flash_probe.cpp
	@mkdir -p $$(@D)
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) -DPROBE_METHOD=$$(PORT_ENUM_$(2)) $$(DEPFLAGS) -c $$< -o $$@

$(BUILD_ROOT)/port/$(1)/only-$(2)/flash_probe.elf: $(BUILD_ROOT)/port/$(1)/port/target/startup.o $(BUILD_ROOT)/port/$(1)/port/target/semihost.o \
		$(BUILD_ROOT)/port/$(1)/only-$(2)/flash_probe.o $(BUILD_ROOT)/port/$(1)/only-$(2)/libevoreg-q16.a
	@$$(if $$(Q),echo "  ARMLD   $$@")
	$$(Q)$$(call PORT_LINK,$(1)) -Wl,-Map,$$@.map $$^ -lgcc -o $$@
endef
$(foreach cpu,$(PORT_CPUS),$(foreach m,$(PORT_METHODS),$(eval $(call port_set,$(cpu),$(m)))))

# The whole library: a firmware calling every entry point.
define port_all
$(BUILD_ROOT)/port/$(1)/flash_all.o: port/tests/flash_probe.cpp
	@mkdir -p $$(@D)
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) -DPROBE_ALL $$(DEPFLAGS) -c $$< -o $$@

$(BUILD_ROOT)/port/$(1)/flash_all.elf: $(BUILD_ROOT)/port/$(1)/port/target/startup.o $(BUILD_ROOT)/port/$(1)/port/target/semihost.o \
		$(BUILD_ROOT)/port/$(1)/flash_all.o $$(PORT_LIB_$(1))
	@$$(if $$(Q),echo "  ARMLD   $$@")
	$$(Q)$$(call PORT_LINK,$(1)) -Wl,-Map,$$@.map $$^ -lgcc -o $$@
endef
$(foreach cpu,$(PORT_CPUS),$(eval $(call port_all,$(cpu))))
PORT_PROBES := $(foreach cpu,$(PORT_CPUS),$(BUILD_ROOT)/port/$(cpu)/flash_all.elf \
                 $(foreach m,$(PORT_METHODS),$(BUILD_ROOT)/port/$(cpu)/only-$(m)/flash_probe.elf))

# The example firmware (port/examples/): C, on Cortex-M4 with a 64 KB RAM
# map, linked with the library built for auto alone; and the same source on
# the host against the fixed library, whose output port-test compares.
PORT_CC ?= arm-none-eabi-gcc
PORT_CFLAGS := -mthumb -mfloat-abi=soft -Os -std=c99 -ffreestanding -ffunction-sections \
               -fdata-sections -fstack-usage $(WARNINGS)
PORT_EXAMPLE := $(BUILD_ROOT)/port/cortex-m4/find_part.elf
PORT_EXAMPLE_HOST := $(BUILD_ROOT)/port/host/find_part
PORT_EXAMPLE_HEADERS := $(wildcard port/examples/*.h) include/evoreg.h port/target/semihost.h
$(BUILD_ROOT)/port/cortex-m4/examples/%.o: port/examples/%.c
	@mkdir -p $(@D)
	@$(if $(Q),echo "  ARMCC   $< (cortex-m4)")
	$(Q)$(PORT_CC) -mcpu=cortex-m4 $(PORT_CFLAGS) $(DEPFLAGS) -c $< -o $@
$(PORT_EXAMPLE): $(BUILD_ROOT)/port/cortex-m4/port/target/startup.o $(BUILD_ROOT)/port/cortex-m4/port/target/semihost.o \
		$(BUILD_ROOT)/port/cortex-m4/examples/find_part.o $(BUILD_ROOT)/port/cortex-m4/examples/board_qemu.o \
		$(BUILD_ROOT)/port/cortex-m4/only-auto/libevoreg-q16.a port/examples/example.ld
	@$(if $(Q),echo "  ARMLD   $@")
	$(Q)$(PORT_CXX) -mcpu=cortex-m4 $(PORT_FLAGS) -nostdlib -T port/examples/example.ld -Wl,--gc-sections \
	  -Wl,-Map,$@.map -Wl,--print-memory-usage $(filter %.o %.a,$^) -lgcc -o $@ > $@.memory.txt

FORCE_PORT:

PORT_BENCH := $(BUILD_ROOT)/port/cortex-m4/target_bench.elf
$(PORT_BENCH): $(PORT_TARGET_SOURCES:%.cpp=$(BUILD_ROOT)/port/cortex-m4/%.o) $(BUILD_ROOT)/port/cortex-m4/port/tests/target_bench.o $(PORT_LIB_cortex-m4)
	$(Q)$(PORT_CXX) -mcpu=cortex-m4 $(PORT_FLAGS) -nostdlib -T port/target/cm.ld -Wl,--gc-sections $^ -lgcc -o $@

# The whole registration (target_register.cpp): on the board, and on the
# host against the fixed library for callgrind. The paper scene's bytes are
# decoded from its PNG on the host.
PORT_PAPER_RAW := $(BUILD_ROOT)/port/paper_scene.raw
$(BUILD_ROOT)/port/host/paper_scene: port/tests/paper_scene.c
	@mkdir -p $(@D)
	$(Q)$(CC) $(C_STD) -O2 $(WARNINGS) $(PKG_CFLAGS) $< -lstb -o $@
$(PORT_PAPER_RAW): $(BUILD_ROOT)/port/host/paper_scene tests/data/astronaut.png
	$(Q)$(BUILD_ROOT)/port/host/paper_scene tests/data/astronaut.png $@

PORT_REGISTER := $(BUILD_ROOT)/port/cortex-m4/target_register.elf
# The same source and the M0's library (Thumb-1), run on the M4 board (its
# PSRAM holds the workspaces; Thumb-1 code runs on a Cortex-M4 as it is).
PORT_REGISTER_M0 := $(BUILD_ROOT)/port/cortex-m0/target_register.elf
PORT_REGISTER_HOST := $(BUILD_ROOT)/port/host/target_register
PORT_REGISTER_DEPS := port/tests/target_register.cpp port/examples/frame.h port/examples/part.h \
                      include/evoreg.h port/runner.h $(PORT_PAPER_RAW)
define port_register
$(BUILD_ROOT)/port/$(1)/port/tests/target_register.o: $(PORT_REGISTER_DEPS)
	@mkdir -p $$(@D)
	@$$(if $$(Q),echo "  ARMCXX  $$< ($(1))")
	$$(Q)$$(PORT_CXX) -mcpu=$(1) $$(PORT_FLAGS) -DEVOREG_PAPER_SCENE='"$$(PORT_PAPER_RAW)"' $$(DEPFLAGS) -c $$< -o $$@
$(BUILD_ROOT)/port/$(1)/target_register.elf: $$(PORT_TARGET_SOURCES:%.cpp=$(BUILD_ROOT)/port/$(1)/%.o) $(BUILD_ROOT)/port/$(1)/port/tests/target_register.o $$(PORT_LIB_$(1))
	@$$(if $$(Q),echo "  ARMLD   $$@")
	$$(Q)$$(call PORT_LINK,$(1)) $$^ -lgcc -o $$@
endef
$(foreach cpu,$(PORT_CPUS),$(eval $(call port_register,$(cpu))))

# The host's fixed library, as make MODE=fixed builds it.
ifeq ($(MODE),fixed)
PORT_HOST_LIB := $(LIB_A)
else
PORT_HOST_LIB := $(BUILD_ROOT)/fixed/libevoreg-q16.a
$(PORT_HOST_LIB): FORCE_PORT
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) MODE=fixed lib-static
endif
$(PORT_EXAMPLE_HOST): port/examples/find_part.c port/examples/board_host.c $(PORT_EXAMPLE_HEADERS) $(PORT_HOST_LIB)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC      $@")
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(WARNINGS) port/examples/find_part.c port/examples/board_host.c \
	  $(PORT_HOST_LIB) -o $@

$(PORT_REGISTER_HOST): $(PORT_REGISTER_DEPS) port/runner.cpp port/host_io.cpp $(PORT_HOST_LIB)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $@")
	$(Q)$(CXX) -std=c++20 $(CXXFLAGS) -DEVOREG_FIXED_POINT -Devoreg=evoreg_q16 $(WARNINGS) \
	  -DEVOREG_PAPER_SCENE='"$(PORT_PAPER_RAW)"' port/tests/target_register.cpp port/runner.cpp \
	  port/host_io.cpp $(PORT_HOST_LIB) -o $@

PORT_QEMU_M4_ICOUNT := timeout 300 $(PORT_QEMU) -M $(PORT_BOARD_cortex-m4) -icount shift=0,sleep=off -nographic \
  -monitor none -serial none -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi

# The whole registrations on M4, and with the M0's code (Thumb-1) on the
# same board, against the host fixed build, and the paper case in 16 KB
# (besides the state) against its default workspace: results bit for bit equal.
# The turned cases' lines (the QQVGA part turned, an angle range) are among
# the ': pose' lines diffed; besides, both must be there with an angle other
# than 0 (PORT_LIB_<cpu> is built with rotation: a library without it would
# refuse their ranges, EVOREG_ERR_CONFIG).
# Issue 18's bound on a registration's stack (the state lives in the
# workspace: EVOREG_STATE_BYTES).
PORT_STACK_LIMIT := 3072
PORT_REGISTER_CHECK = \
	$(PORT_QEMU_M4_ICOUNT) -kernel $(PORT_REGISTER) < /dev/null > $(BUILD_ROOT)/port/register-m4.txt || \
	  { cat $(BUILD_ROOT)/port/register-m4.txt; echo "the registrations failed on the board" >&2; exit 1; }; \
	$(PORT_QEMU_M4_ICOUNT) -kernel $(PORT_REGISTER_M0) < /dev/null > $(BUILD_ROOT)/port/register-m0.txt || \
	  { cat $(BUILD_ROOT)/port/register-m0.txt; echo "the registrations failed on the board (cortex-m0 code)" >&2; exit 1; }; \
	$(PORT_REGISTER_HOST) > $(BUILD_ROOT)/port/register-host.txt; \
	if ! diff <(grep ': pose' $(BUILD_ROOT)/port/register-m4.txt) <(grep ': pose' $(BUILD_ROOT)/port/register-host.txt); then \
	  echo "the board's results differ from the host fixed build's" >&2; exit 1; fi; \
	echo "  CHECK   the board's registrations equal the host fixed build's, bit for bit"; \
	if ! diff <(grep ': pose' $(BUILD_ROOT)/port/register-m0.txt) <(grep ': pose' $(BUILD_ROOT)/port/register-host.txt); then \
	  echo "the board's results with the M0's code (Thumb-1) differ from the host fixed build's" >&2; exit 1; fi; \
	echo "  CHECK   the same with the M0's code (Thumb-1, on the M4 board): the host fixed build's, bit for bit"; \
	if ! diff <(grep '^paper case.*: pose' $(BUILD_ROOT)/port/register-m4.txt | sed 's/.*: pose//') \
	          <(grep '^lowmem.*: pose' $(BUILD_ROOT)/port/register-m4.txt | sed 's/.*: pose//'); then \
	  echo "the 16 KB (+ state) workspace's result differs from the default's" >&2; exit 1; fi; \
	echo "  CHECK   the paper case in 16 KB + the state: the default's result, bit for bit"; \
	if ! diff <(grep '^zncc paper case.*: pose' $(BUILD_ROOT)/port/register-m4.txt | sed 's/.*: pose//') \
	          <(grep '^zncc lowmem.*: pose' $(BUILD_ROOT)/port/register-m4.txt | sed 's/.*: pose//'); then \
	  echo "the zero-mean objective's 16 KB (+ state + rows) result differs from the default's" >&2; exit 1; fi; \
	echo "  CHECK   the zncc paper case in 16 KB + the state + its rows: the default's result, bit for bit"; \
	turned=$$(grep -E '^(turned|small-turn) .*: pose -?[0-9]+ -?[0-9]+ -?[0-9]+ angle -?[0-9]+ ' $(BUILD_ROOT)/port/register-m4.txt | \
	  sed -E 's/.*: pose -?[0-9]+ -?[0-9]+ -?[0-9]+ angle (-?[0-9]+) .*/\1/'); \
	if [ "$$(echo $$turned | wc -w)" -ne 2 ]; then \
	  echo "the board did not print both turned registrations with their angle: $$turned" >&2; exit 1; fi; \
	for a in $$turned; do if [ "$$a" -eq 0 ]; then \
	  echo "a turned registration's angle is 0 on the board (rotation not built?)" >&2; exit 1; fi; done; \
	echo "  CHECK   the turned registrations (any turn; within 10 degrees) on M4 and with the M0's code: the host fixed build's, bit for bit, angle included ($$(echo $$turned | sed 's/ / and /') / 65536 degree)"; \
	peak() { awk '/peak stack/ {if ($$(NF - 1) > p) p = $$(NF - 1)} END {print p + 0}' "$$1"; }; \
	m4=$$(peak $(BUILD_ROOT)/port/register-m4.txt); m0=$$(peak $(BUILD_ROOT)/port/register-m0.txt); \
	if [ "$$m4" -gt $(PORT_STACK_LIMIT) ] || [ "$$m0" -gt $(PORT_STACK_LIMIT) ]; then \
	  echo "a registration's peak stack, $$m4 B on M4 and $$m0 B with the M0's code, is above $(PORT_STACK_LIMIT) B" >&2; exit 1; fi; \
	echo "  CHECK   a whole registration's peak stack: $$m4 B on M4, $$m0 B with the M0's code (at most $(PORT_STACK_LIMIT) B)"

port-bench: $(PORT_BENCH) $(PORT_REGISTER) $(PORT_REGISTER_M0) $(PORT_REGISTER_HOST) ## Instructions per evaluation and per whole registration on Cortex-M4 (QEMU -icount, SysTick) against the host (callgrind)
	@$(PORT_QEMU_M4_ICOUNT) -kernel $(PORT_BENCH) < /dev/null
	@set -e; echo "== a whole registration, auto (port/tests/target_register.cpp)"; \
	$(PORT_REGISTER_CHECK); \
	sed 's/^/    /' $(BUILD_ROOT)/port/register-m4.txt; \
	printf '  %-18s %16s %16s %8s\n' "" "cortex-m4 (qemu)" "x86-64 (callgrind)" "ratio"; \
	for c in paper lowmem qqvga turned small-turn; do \
	  m4=$$(grep -A2 "^$$c" $(BUILD_ROOT)/port/register-m4.txt | awk '/instructions/{print $$2}'); \
	  host=$$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect=evoreg_q16_register \
	    $(PORT_REGISTER_HOST) $$c 2>&1 | awk '/Collected/{print $$4}'); \
	  printf '  %-18s %16s %16s %8s\n' "$$c" $$m4 $$host $$(awk -v a=$$m4 -v b=$$host 'BEGIN{printf "%.2f", a / b}'); \
	done; \
	echo "  target (issue 11): the paper case <= 20000000 instructions on M4 (missed)"

.PHONY: port port-test port-bench deps-port FORCE_PORT
deps-port: ## The firmware port's packages (gcc-arm-none-eabi, qemu-system-arm)

port: $(foreach cpu,$(PORT_CPUS),$(PORT_LIB_$(cpu)) $(PORT_ELF_$(cpu))) $(PORT_PROBES) $(PORT_EXAMPLE) ## Cross-build for Cortex-M4 and M0, print the footprint (whole library and one method), check symbols
	@set -e; for cpu in $(PORT_CPUS); do \
	  dir=$(BUILD_ROOT)/port/$$cpu; lib=$$dir/libevoreg-q16.a; \
	  echo "== $$cpu: $$lib"; \
	  $(PORT_SIZE) -t $$lib | tail -1 | awk '{printf "  archive text %s  data %s  bss %s (bytes)\n", $$1, $$2, $$3}'; \
	  echo "  worst stack frames:"; \
	  cat $$dir/lib/*/*.su | awk -F'\t' '{print $$2, $$1}' | sort -n | tail -3 | sed 's/^/    /'; \
	  sed 's/^/  /' $$dir/memory.txt | grep -E 'FLASH|RAM'; \
	  need=$$($(PORT_NM) -u $$lib | awk 'NF==2{print $$2}' | sort -u); \
	  have=$$($(PORT_NM) --defined-only $$lib | awk 'NF==3{print $$3}' | sort -u); \
	  bad=$$(comm -23 <(echo "$$need") <(echo "$$have") | grep -vxF $(foreach s,$(PORT_ALLOWED),-e $(s)) || true); \
	  if [ -n "$$bad" ]; then echo "$$lib needs symbols outside the allowlist: $$bad" >&2; exit 1; fi; \
	  echo "  CHECK   archive needs only: $$(comm -23 <(echo "$$need") <(echo "$$have") | tr '\n' ' ')"; \
	  bad=$$($(PORT_NM) $$dir/target_tests.elf | awk '{print $$NF}' | grep -E $(PORT_DENIED) || true); \
	  if [ -n "$$bad" ]; then echo "$$dir/target_tests.elf contains denied symbols: $$bad" >&2; exit 1; fi; \
	  echo "  CHECK   test image: no heap, exception, libm, printf or soft-float symbols"; \
	done
	@set -e; share() { awk -f port/flash_share.awk $$1.map | cut -d' ' -f1; }; \
	echo "== flash (bytes, -Os): the library's share of a firmware linked with --gc-sections"; \
	echo "   (libgcc's helpers and the firmware's own code apart; port/README.md)"; \
	printf '  %-48s %10s %10s\n' "" $(PORT_CPUS); \
	printf '  %-48s' "archive, every section (nothing dropped)"; \
	for cpu in $(PORT_CPUS); do printf ' %10s' $$($(PORT_SIZE) -t $(BUILD_ROOT)/port/$$cpu/libevoreg-q16.a | tail -1 | awk '{print $$1 + $$2}'); done; echo; \
	printf '  %-48s' "whole library: every entry point and method"; \
	for cpu in $(PORT_CPUS); do printf ' %10s' $$(share $(BUILD_ROOT)/port/$$cpu/flash_all.elf); done; echo; \
	echo "  one method: -DEVOREG_METHODS=EVOREG_METHOD_<M>, a firmware calling"; \
	echo "  evoreg_config_init, evoreg_workspace_size and evoreg_register:"; \
	for m in $(PORT_METHODS); do \
	  printf '  %-48s' "    $$m"; \
	  for cpu in $(PORT_CPUS); do printf ' %10s' $$(share $(BUILD_ROOT)/port/$$cpu/only-$$m/flash_probe.elf); done; echo; \
	done; \
	echo "  targets (issue 18): whole library <= 32768 on M4, auto alone <= 16384 on M4 and M0 (issue 11's, 12288 and 6144, were older)"; \
	echo "== the example firmware, $(PORT_EXAMPLE) (cortex-m4, auto alone, 64 KB RAM map)"; \
	sed 's/^/  /' $(PORT_EXAMPLE).memory.txt | grep -E 'FLASH|RAM'; \
	echo "  of its flash, the library's $$(share $(PORT_EXAMPLE)) bytes"; \
	for f in $(PORT_PROBES) $(PORT_EXAMPLE); do \
	  bad=$$($(PORT_NM) $$f | awk '{print $$NF}' | grep -E $(PORT_DENIED) || true); \
	  if [ -n "$$bad" ]; then echo "$$f contains denied symbols: $$bad" >&2; exit 1; fi; \
	done; \
	echo "  CHECK   flash probes and example: no heap, exception, libm, printf or soft-float symbols"

port-test: port $(PORT_EXAMPLE_HOST) $(PORT_REGISTER) $(PORT_REGISTER_M0) $(PORT_REGISTER_HOST) ## Run the on-target tests, the one-method firmwares, the example firmware and the whole registrations (turned ones too; M4 and the M0's code) under QEMU (M4 on mps2-an386, M0 on microbit)
	@set -e; for cpu in $(PORT_CPUS); do \
	  case $$cpu in cortex-m4) board=$(PORT_BOARD_cortex-m4);; cortex-m0) board=$(PORT_BOARD_cortex-m0);; esac; \
	  echo "  QEMU    $$cpu on $$board"; \
	  timeout 120 $(PORT_QEMU) -M $$board -nographic -monitor none -serial none \
	    -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
	    -kernel $(BUILD_ROOT)/port/$$cpu/target_tests.elf < /dev/null; \
	  for m in $(PORT_METHODS); do \
	    printf '  QEMU    %s: ' $$cpu; \
	    timeout 120 $(PORT_QEMU) -M $$board -nographic -monitor none -serial none \
	      -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
	      -kernel $(BUILD_ROOT)/port/$$cpu/only-$$m/flash_probe.elf < /dev/null; \
	  done; \
	done
	@set -e; echo "  QEMU    the example firmware, port/examples/find_part.c (cortex-m4, -icount shift=0)"; \
	$(PORT_QEMU_M4_ICOUNT) -kernel $(PORT_EXAMPLE) < /dev/null > $(BUILD_ROOT)/port/find_part-m4.txt || \
	  { cat $(BUILD_ROOT)/port/find_part-m4.txt; echo "the example firmware failed" >&2; exit 1; }; \
	sed 's/^/    /' $(BUILD_ROOT)/port/find_part-m4.txt; \
	$(PORT_EXAMPLE_HOST) > $(BUILD_ROOT)/port/find_part-host.txt; \
	unsized() { sed 's/, workspace [0-9]* bytes//' "$$1"; }; \
	if ! diff <(grep -v '^evoreg_register:' $(BUILD_ROOT)/port/find_part-m4.txt | unsized /dev/stdin) \
	          <(unsized $(BUILD_ROOT)/port/find_part-host.txt); then \
	  echo "the example firmware's output differs from the host fixed build's" >&2; exit 1; fi; \
	echo "  CHECK   the example prints the host fixed build's pose, bit for bit (the workspace's size apart: the state's pointers)"
	@set -e; echo "  QEMU    whole registrations, port/tests/target_register.cpp (cortex-m4, and the M0's code on the same board; -icount shift=0)"; \
	$(PORT_REGISTER_CHECK)

