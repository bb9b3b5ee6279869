# The library's sources, listed once for every build that compiles them.
LIB_SOURCES := \
	lib/annealing.cpp \
	lib/api.cpp \
	lib/block_bound.cpp \
	lib/box_filter.cpp \
	lib/certify.cpp \
	lib/coarse_scan.cpp \
	lib/descent.cpp \
	lib/evaluation_memo.cpp \
	lib/exhaustive.cpp \
	lib/footprint_cache.cpp \
	lib/footprint_sizes.cpp \
	lib/image_pyramid.cpp \
	lib/genetic.cpp \
	lib/grid.cpp \
	lib/layout.cpp \
	lib/nelder_mead.cpp \
	lib/objective.cpp \
	lib/polish.cpp \
	lib/pyramid_search.cpp \
	lib/registration.cpp \
	lib/resample.cpp \
	lib/run.cpp \
	lib/simplex.cpp \
	lib/ssd.cpp \
	lib/swarm.cpp \
	lib/validate.cpp \
	lib/verdict.cpp \
	lib/workspace_plan.cpp
