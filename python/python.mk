# The Python binding (python/): its pytest tests, run against the tree's
# shared library and the package's sources, nothing installed, and against
# the tree's tool (the tests that hold the package to `evoreg register`).
# Included by the top-level Makefile after LIB_SO, TOOL, BUILD_ROOT and
# need_packages.

## PYTHON_FOR_TESTS  the python3 that runs the binding's tests (/usr/bin/python3)
PYTHON_FOR_TESTS ?= /usr/bin/python3
PACKAGES_PYTHON  := python3-numpy=python:numpy python3-pytest=python:pytest

.PHONY: python-test deps-python

ifeq ($(MODE),fixed)
# The binding has no fixed-point mode: it tests the float build's library.
python-test:
	$(Q)$(MAKE) $(SUBMAKE_FLAGS) -f $(firstword $(MAKEFILE_LIST)) MODE=float python-test
else
python-test: $(LIB_SO) $(TOOL) ## Run the Python binding's tests (python/tests) against BUILD_ROOT/host/libevoreg.so and the tool
	@$(if $(Q),echo "  PYTEST  python/tests")
	$(Q)EVOREG_LIBRARY=$(abspath $(LIB_SO)) EVOREG_TOOL=$(abspath $(TOOL)) PYTHONDONTWRITEBYTECODE=1 \
	  $(PYTHON_FOR_TESTS) -m pytest -q python/tests
endif

deps-python: ## The Python tests' packages (python3-numpy, python3-pytest)
