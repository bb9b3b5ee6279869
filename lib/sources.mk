# The library's sources, listed once for every build that compiles them.
LIB_SOURCES := \
	lib/api.cpp \
	lib/exhaustive.cpp \
	lib/footprint_cache.cpp \
	lib/objective.cpp \
	lib/registration.cpp \
	lib/resample.cpp \
	lib/run.cpp \
	lib/ssd.cpp \
	lib/validate.cpp
