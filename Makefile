# diffkin: the two commands of the README, and their parts.
#   make demo   FK and the three Jacobians of a built-in robot (installs what it needs)
#   make test   every test of every language (installs what it needs)
#   make docs   the documentation site, into build/site (mkdocs build --strict)
#   make bench  diffkin against the peers, side by side; writes docs/performance.md

PYTHON := .venv/bin/python
CPP_BUILD := build/cpp

.PHONY: demo test test-cpp test-python test-java test-conformance test-consumer test-examples docs setup vectors bench
.PHONY: test-codegen test-symbolic bench-symbolic

demo: setup
	$(PYTHON) examples/demo.py

setup:
	scripts/setup python

test: test-cpp test-python test-examples test-conformance test-java test-consumer docs test-codegen
	@echo "make test: all suites passed"

test-cpp:
	scripts/setup system
	cmake -S cpp -B $(CPP_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(CPP_BUILD)
	cd $(CPP_BUILD) && ctest --output-on-failure

test-python: setup
	$(PYTHON) -m pytest -q python/tests

test-examples: setup
	for example in examples/*.py; do echo "$$example"; $(PYTHON) "$$example" >/dev/null || exit 1; done

docs: setup
	NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict --quiet

test-conformance: setup
	python3 spec/conformance/check.py python
	python3 spec/conformance/check.py cpp
	if [ -x java/conformance ]; then python3 spec/conformance/check.py java; fi

test-java:
	if [ -f java/pom.xml ]; then cd java && mvn -q -B test; fi

test-consumer:
	scripts/setup system
	rm -rf build/consumer build/prefix
	cmake -S cpp -B build/consumer/diffkin -G Ninja -DDIFFKIN_BUILD_TESTS=OFF -DCMAKE_INSTALL_PREFIX=$(CURDIR)/build/prefix >/dev/null
	cmake --install build/consumer/diffkin >/dev/null
	cmake -S examples/cpp-consumer -B build/consumer/app -G Ninja -DCMAKE_PREFIX_PATH=$(CURDIR)/build/prefix >/dev/null
	cmake --build build/consumer/app
	build/consumer/app/consumer models/puma560.json

# Generated code (docs/symbolic.md) for one robot of each form in C, C++, Java, Octave and
# the Wolfram Language, each run in its own toolchain against spec/vectors, and the Wolfram
# Language package's conformance in Mathics3. test-symbolic runs every vector robot.
test-codegen:
	scripts/setup symbolic
	$(PYTHON) spec/codegen/check.py
	python3 spec/conformance/check.py wolfram

test-symbolic:
	scripts/setup symbolic
	$(PYTHON) spec/codegen/check.py --all
	python3 spec/conformance/check.py wolfram
	$(PYTHON) -m pytest -q python/tests/test_symbolic.py

# Derivation and generation times, and generated C++ against the generic path (not part of
# test); writes its section of docs/performance.md.
bench-symbolic:
	scripts/setup symbolic-bench
	$(PYTHON) bench/symbolic.py --page

# Benchmarks (not part of test): diffkin against Pinocchio, KDL, roboticstoolbox and
# modern_robotics in one run; writes docs/performance.md and its plots.
bench:
	scripts/setup bench
	cmake -S bench -B build/bench -G Ninja -DPEERS_PREFIX=$(CURDIR)/$(wildcard .venv-peers/lib/python3*/site-packages/cmeel.prefix) >/dev/null
	cmake --build build/bench
	cd java && mvn -q -B -f bench/pom.xml package
	.venv-peers/bin/python bench/report.py --cpp build/bench/diffkin_bench --python .venv-peers/bin/python

vectors:
	scripts/setup peers
	.venv-peers/bin/python spec/generate_vectors.py
	.venv-peers/bin/python spec/generate_analysis_vectors.py
