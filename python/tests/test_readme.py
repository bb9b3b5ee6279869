"""python/README.md's examples, run as doctests: they show what the package
prints. `scene` is tests/data/astronaut.png, as the README says."""

import doctest
import os

import numpy as np
import pytest

import evoreg
from conftest import PACKAGE_ROOT

README = os.path.join(PACKAGE_ROOT, "README.md")


def test_the_readmes_examples_print_what_they_show(astronaut):
    if not os.path.exists(README):
        pytest.skip(f"{README} not found")
    text = open(README).read()
    test = doctest.DocTestParser().get_doctest(
        text, {"scene": np.array(astronaut), "np": np, "evoreg": evoreg}, "README.md", README, 0)
    assert len(test.examples) > 30
    runner = doctest.DocTestRunner(optionflags=0)
    out = []
    runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)
