# The library's sources, listed once for every build that compiles them,
# a layer at a time from the ground up (lib/README.md).
LIB_SOURCES := \
	lib/common/footprint_sizes.cpp \
	lib/kernels/box_filter.cpp \
	lib/kernels/image_pyramid.cpp \
	lib/kernels/mask.cpp \
	lib/kernels/moments.cpp \
	lib/kernels/resample.cpp \
	lib/kernels/scan_moments.cpp \
	lib/kernels/ssd.cpp \
	lib/kernels/turned.cpp \
	lib/objective/block_bound.cpp \
	lib/objective/error.cpp \
	lib/objective/evaluation_memo.cpp \
	lib/objective/footprint_cache.cpp \
	lib/objective/objective.cpp \
	lib/objective/turned_objective.cpp \
	lib/objective/verdict.cpp \
	lib/objective/zero_mean_bound.cpp \
	lib/optim/descent.cpp \
	lib/optim/grid.cpp \
	lib/optim/nelder_mead.cpp \
	lib/optim/run.cpp \
	lib/optim/settings.cpp \
	lib/methods/annealing.cpp \
	lib/methods/auto.cpp \
	lib/methods/certify.cpp \
	lib/methods/coarse_scan.cpp \
	lib/methods/exhaustive.cpp \
	lib/methods/genetic.cpp \
	lib/methods/polish.cpp \
	lib/methods/pyramid_search.cpp \
	lib/methods/simplex.cpp \
	lib/methods/swarm.cpp \
	lib/methods/turned_proof.cpp \
	lib/methods/turned_search.cpp \
	lib/registration/registration.cpp \
	lib/registration/registration_instances.cpp \
	lib/registration/registration_verdict.cpp \
	lib/registration/validate.cpp \
	lib/registration/workspace_plan.cpp \
	lib/api/api.cpp \
	lib/api/layout.cpp

# Every header (and assembly fragment) the sources include: a change to
# any rebuilds the library.
LIB_HEADERS := $(wildcard lib/*/*.h lib/*/*/*.inc)
