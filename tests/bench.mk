# bench-user, bench-kinds, bench-occlusion, bench-rotation, bench-stereo and bench-stop: benchmarks of "a user's case" (not tests).
# Included from the Makefile; uses its BUILD, LIB_A, CC, CFLAGS, Q, ...

BENCH_USER := $(BUILD)/tests/bench_user
# Extra arguments, e.g. make bench-user BENCH_USER_ARGS="--method simplex --cases 40"
BENCH_USER_ARGS ?=
# bench-kinds: the same program on images of other kinds (tests/data/kinds/), every failure
# checked with the exhaustive method; extra arguments, e.g. BENCH_KINDS_ARGS="--cases 5", or
# the exhaustive method itself: BENCH_KINDS_ARGS="--method exhaustive --budget 4294967295
# --pixel-budget 0"
BENCH_KINDS_ARGS ?=
## BENCH_USER_ARGS   extra arguments of make bench-user, e.g. "--method simplex --cases 40"
## BENCH_KINDS_ARGS  extra arguments of make bench-kinds, e.g. "--cases 5"
## BENCH_STOP_ARGS   extra arguments of make bench-stop
## BENCH_OCCLUSION_ARGS  extra arguments of make bench-occlusion, e.g. "--objective ssd"
BENCH_OCCLUSION_ARGS ?=
## BENCH_ROTATION_ARGS  extra arguments of make bench-rotation, e.g. "--cases 40" or "--angles 0,0"
BENCH_ROTATION_ARGS ?=
## BENCH_STEREO_ARGS  extra arguments of make bench-stereo, e.g. "--objective ssd" or "--change gamma"
BENCH_STEREO_ARGS ?=

.PHONY: bench-user bench-kinds bench-occlusion bench-rotation bench-stereo

# C, against the public header only; the archive needs no libstdc++.
$(BENCH_USER): tests/bench_user.c $(LIB_A)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC      $@")
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(MODE_FLAGS) $(WARNINGS) -Wno-conversion $(PKG_CFLAGS) \
	  $(LDFLAGS) $(DEPFLAGS) -MF $@.d -MT $@ tests/bench_user.c $(LIB_A) $(TOOL_LIBS) -o $@

bench-user: $(BENCH_USER) ## Register user-like resized crops (and the paper case, scene sizes): success, time, verdict
	$(Q)$(BENCH_USER) --group all $(BENCH_USER_ARGS)

bench-kinds: $(BENCH_USER) ## User-like crops and whole-scene templates of other kinds of image (text, chessboard, textures, microscopy...): a table per image
	$(Q)$(BENCH_USER) --group kinds,kinds-native,whole --check-misses $(BENCH_KINDS_ARGS)

bench-occlusion: $(BENCH_USER) ## User and kinds crops with 30% of the template replaced, registered without and with its mask
	$(Q)$(BENCH_USER) --group occlusion,occlusion-kinds $(BENCH_OCCLUSION_ARGS)

# Each failure checked by evoreg_evaluate_turned() at the truth (one evaluation: cheap).
bench-rotation: $(BENCH_USER) ## User and kinds crops turned by any angle (and by up to 10 degrees), searched with rotation
	$(Q)$(BENCH_USER) --group rotated,rotated-small,rotated-kinds --check-misses $(BENCH_ROTATION_ARGS)

# A real second picture (tests/data/stereo/): crops on a surface facing the cameras, then on
# slanted surfaces too (disparities within 3 px), whose other view is the crop stretched.
bench-stereo: $(BENCH_USER) ## Crops of one view of a rectified stereo pair looked for in the other (a real second picture)
	$(Q)$(BENCH_USER) --group stereo --check-misses $(BENCH_STEREO_ARGS)
	$(Q)$(BENCH_USER) --group stereo --stereo-spread 3 --check-misses $(BENCH_STEREO_ARGS)

# How fast a stopped run returns (budget 1; a callback that stops at once).
BENCH_STOP := $(BUILD)/tests/bench_stop
$(BENCH_STOP): tests/bench_stop.c $(LIB_A)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CC      $@")
	$(Q)$(CC) $(C_STD) $(CFLAGS) $(MODE_FLAGS) $(WARNINGS) -Wno-conversion $(LDFLAGS) \
	  $(DEPFLAGS) -MF $@.d -MT $@ tests/bench_stop.c $(LIB_A) -lm -o $@

.PHONY: bench-stop
bench-stop: $(BENCH_STOP) ## Median time to return with budget 1 or a callback that stops at once, 4096^2 scene, every method
	$(Q)$(BENCH_STOP) $(BENCH_STOP_ARGS)
