# diffkin: the two commands of the README, and their parts.
#   make demo   FK and the three Jacobians of a built-in robot (installs what it needs)
#   make test   every test of every language (installs what it needs)
#   make lint   the formatters' checks and the linters of every language (in make test)
#   make format the formatters, applied
#   make test-headers  each public header compiled alone
#   make docs   the documentation site, into build/site (mkdocs build --strict)
#   make bench  diffkin against the peers, side by side; writes docs/performance.md
#   make extras the Python package with and without its extras, in fresh environments, and their sizes
#   make bench-ik  inverse kinematics against KDL, roboticstoolbox and TRAC-IK; its section of docs/performance.md
#   make bench-sweep  dk.sweep in-process and on a two-worker Dask cluster, 10^6 to 10^8; its section of docs/performance.md
#   make viewer-pictures  the viewer's reference picture and the README's screenshot, anew

PYTHON := .venv/bin/python
CPP_BUILD := build/cpp

.PHONY: demo test test-cpp test-python test-java test-java-consumer test-conformance test-consumer test-packaging test-examples test-octave docs setup vectors bench bench-octave extras
.PHONY: test-ik-cpp bench-ik test-cpp-clang test-cpp-tsan test-export
.PHONY: test-fuzz fuzz
.PHONY: test-viewer viewer-pictures
.PHONY: test-codegen test-symbolic bench-symbolic
.PHONY: test-sweep bench-sweep bench-frames
.PHONY: lint format test-headers

demo: setup
	$(PYTHON) examples/demo.py

setup:
	scripts/setup python

test: lint test-cpp test-cpp-clang test-cpp-tsan test-fuzz test-ik-cpp test-python test-viewer test-examples test-conformance test-java test-java-consumer test-export test-consumer test-packaging test-octave test-codegen docs
	@echo "make test: all suites passed"

# The formatters' checks and the linters: clang-format (.clang-format) on the C++, ruff
# (ruff.toml) and mypy on the Python, spotless (palantir-java-format, java/pom.xml) on the Java;
# MISS_HIT checks the MATLAB in test-octave. `make format` applies the three formatters.
SOURCES = git ls-files --cached --others --exclude-standard
CPP_SOURCES = $(SOURCES) '*.cpp' '*.hpp' '*.h' '*.inl' '*.cc' '*.c'
lint:
	scripts/setup lint
	$(CPP_SOURCES) | xargs .venv/bin/clang-format --dry-run -Werror
	.venv/bin/ruff format --check --quiet
	.venv/bin/ruff check --quiet
	.venv/bin/mypy --config-file python/pyproject.toml --cache-dir build/mypy-cache python/diffkin
	cd java && mvn -q -B spotless:check

format:
	scripts/setup lint
	$(CPP_SOURCES) | xargs .venv/bin/clang-format -i
	.venv/bin/ruff format --quiet
	.venv/bin/ruff check --fix --quiet
	cd java && mvn -q -B spotless:apply

test-cpp:
	scripts/setup system
	cmake -S cpp -B $(CPP_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DDIFFKIN_HEADER_CHECK=OFF >/dev/null
	cmake --build $(CPP_BUILD)
	cd $(CPP_BUILD) && ctest --output-on-failure

# Each public header compiled alone (DIFFKIN_HEADER_CHECK, cpp/CMakeLists.txt): one that
# forgets an include fails. Some 2.5 CPU minutes, so not in make test.
test-headers:
	scripts/setup system
	cmake -S cpp -B build/cpp-headers -G Ninja -DCMAKE_BUILD_TYPE=Release -DDIFFKIN_HEADER_CHECK=ON >/dev/null
	cmake --build build/cpp-headers --target diffkin_header_alone

# diffkin::ik's GoogleTest suite, a CMake project of its own over the library (cpp/tests/ik).
test-ik-cpp:
	scripts/setup system
	cmake -S cpp/tests/ik -B build/ik-tests -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build build/ik-tests
	cd build/ik-tests && ctest --output-on-failure

test-python: setup
	$(PYTHON) -m pytest -q python/tests

# The viewer in Debian's Chromium, headless: the page, its numbers, a picture, the latency
# of a slider move (written to build/viewer/latency.json).
test-viewer: setup
	scripts/setup browser
	$(PYTHON) -m pytest -q -s -rs python/browser_tests

viewer-pictures: setup
	scripts/setup browser
	$(PYTHON) python/browser_tests/pictures.py

# From a temporary folder: the examples load the built-in models by name, as from anywhere.
test-examples: setup
	dir="$$(mktemp -d)" && for example in examples/*.py; do echo "$$example"; \
	  (cd "$$dir" && $(CURDIR)/$(PYTHON) "$(CURDIR)/$$example" >/dev/null) || exit 1; done; rm -rf "$$dir"

# Not --quiet: it hides the warnings from --strict, which then passes a broken page.
docs: setup
	NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict

# Every runner of spec/conformance/runners/ against the vectors (a slow runner, the Wolfram
# Language's in Mathics3, on two cases of each frames group; make test-symbolic sends it all).
test-conformance: setup
	python3 spec/conformance/check.py --all

test-java:
	if [ -f java/pom.xml ]; then cd java && mvn -q -B test; fi

# The jar as a downstream Maven project gets it, from a temporary local repository.
test-java-consumer:
	examples/java-consumer/check

# The MATLAB/Octave package (matlab/): its tests with the compiled file and in pure M, and
# the linters (MISS_HIT as MATLAB and as Octave, its style, and the functions one of the two
# lacks); its conformance runs in test-conformance.
OCTAVE := octave-cli --no-history --quiet -p matlab -p matlab/tests
test-octave:
	scripts/setup octave
	$(OCTAVE) --eval "exit(run_tests() > 0)"
	DIFFKIN_NO_COMPILED=1 $(OCTAVE) --eval "exit(run_tests() > 0)"
	.venv/bin/mh_lint --matlab 2020b matlab bench/octave
	.venv/bin/mh_lint --octave 7.2 matlab bench/octave
	.venv/bin/mh_style --matlab 2020b matlab
	python3 matlab/tools/check_functions.py matlab

# The C++ suite again with Clang and LLVM's libc++ (GoogleTest built from Debian's sources
# for them) under AddressSanitizer and UndefinedBehaviorSanitizer, every SIMD level as with
# GCC: a memory error, a leak or undefined behaviour fails it. The three files that compile the
# kernel's levels at -O0 (DIFFKIN_KERNEL_TEST_OPTIONS), the others at -O1.
SANITIZERS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
test-cpp-clang:
	scripts/setup clang
	cmake -S cpp -B build/cpp-clang -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++ \
	  "-DCMAKE_CXX_FLAGS=-stdlib=libc++ $(SANITIZERS)" "-DCMAKE_EXE_LINKER_FLAGS=$(SANITIZERS)" -DDIFFKIN_KERNEL_TEST_OPTIONS=-O0 \
	  -DDIFFKIN_GTEST_SOURCE_DIR=/usr/src/googletest -DDIFFKIN_BUILD_TOOLS=OFF -DDIFFKIN_HEADER_CHECK=OFF >/dev/null
	cmake --build build/cpp-clang
	cd build/cpp-clang && ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1 \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure

# The thread pool and batches from several threads at once (diffkin_thread_tests: test_batch.cpp,
# test_kernel.cpp and test_concurrency.cpp) under ThreadSanitizer, at every SIMD level; a data race fails it.
test-cpp-tsan:
	scripts/setup clang
	cmake -S cpp -B build/cpp-tsan -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g -DNDEBUG" -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DDIFFKIN_BUILD_TOOLS=OFF >/dev/null
	cmake --build build/cpp-tsan --target diffkin_thread_tests
	for level in scalar sse2 avx2 avx512; do \
	  DIFFKIN_SIMD=$$level TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build/cpp-tsan/diffkin_thread_tests --gtest_brief=1; \
	  status=$$?; [ $$status -eq 0 ] || [ $$status -eq 77 ] || exit $$status; done

# The readers fuzzed (cpp/fuzz/run): model-file text, URDF text and conformance requests, by
# libFuzzer in C++ (Clang, AddressSanitizer and UndefinedBehaviorSanitizer, build/fuzz) and by
# atheris in Python, FUZZ_SECONDS each; a finding fails it and leaves its input in
# build/fuzz/findings/. `make fuzz` runs them longer. Java's FuzzTest runs in test-java.
FUZZ_SECONDS := 20
test-fuzz:
	scripts/setup fuzz
	cmake -S cpp/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
	cmake --build build/fuzz
	FUZZ_SECONDS=$(FUZZ_SECONDS) PYTHON=$(PYTHON) cpp/fuzz/run

fuzz:
	$(MAKE) test-fuzz FUZZ_SECONDS=600

# Exported URDFs checked from outside diffkin: the samples of spec/export_samples.py (every
# built-in model, every vector robot, names that need escaping, mimic joints, an off-chain
# leader) exported by the Python package (the C++ core's to_urdf) and by Java's toUrdf, each
# through urdfdom's check_urdf and Pinocchio (spec/check_exported_urdf.py).
test-export: setup
	scripts/setup export
	rm -rf build/export
	$(PYTHON) spec/export_samples.py build/export/python
	if [ -f java/pom.xml ]; then cd java && mvn -q -B test -Dtest=ExportSamplesTest -Dsurefire.failIfNoSpecifiedTests=false \
	  -Ddiffkin.export.dir=$(CURDIR)/build/export/java; fi
	.venv-pin/bin/python spec/check_exported_urdf.py build/export/python $(if $(wildcard java/pom.xml),build/export/java)

# The C++ package installed, its prefix moved, and consumers built against it (CMake's
# diffkin::diffkin and diffkin::core, pkg-config); cpp/ as a subproject builds no tests.
test-consumer:
	scripts/setup cpp-packaging
	examples/cpp-consumer/check

# The Python sdist, a wheel built from it in isolation and repaired by auditwheel, installed
# into a fresh environment outside the checkout and run from an empty folder.
test-packaging:
	scripts/setup packaging
	examples/python-consumer/check

# The Python package with each extra, each in a fresh environment from PyPI, and the size
# each adds (not part of test: it downloads numpy, matplotlib, ... when pip has no cache).
extras:
	scripts/extras

# Generated code (docs/symbolic.md) for one robot of each form in C, C++, Java, Octave and
# the Wolfram Language, each run in its own toolchain against spec/vectors (the Wolfram
# Language package's conformance runs in test-conformance). test-symbolic runs every vector
# robot, and the package's conformance on every frames case (Mathics3 takes some 3 s a case).
test-codegen:
	scripts/setup symbolic
	$(PYTHON) spec/codegen/check.py

test-symbolic:
	scripts/setup symbolic
	$(PYTHON) spec/codegen/check.py --all
	python3 spec/conformance/check.py wolfram
	DIFFKIN_SYMBOLIC_ALL=1 $(PYTHON) -m pytest -q python/tests/test_symbolic.py

# Derivation and generation times, and generated C++ against the generic path (not part of
# test); writes its section of docs/performance.md.
bench-symbolic:
	scripts/setup symbolic-bench
	$(PYTHON) bench/symbolic.py --page

# Benchmarks (not part of test): diffkin against Pinocchio, KDL, roboticstoolbox and
# modern_robotics in one run; writes docs/performance.md and its plots.
# The C++ benchmark's build, against the peers in .venv-peers (scripts/setup bench).
BENCH_CONFIGURE = cmake -S bench -B build/bench -G Ninja \
  -DPEERS_PREFIX=$(CURDIR)/$(wildcard .venv-peers/lib/python3*/site-packages/cmeel.prefix) \
  -DMUJOCO_DIR=$(CURDIR)/$(wildcard .venv-peers/lib/python3*/site-packages/mujoco) >/dev/null
bench:
	scripts/setup bench
	scripts/setup octave
	$(BENCH_CONFIGURE)
	cmake --build build/bench
	cd java && mvn -q -B -f bench/pom.xml package
	scripts/setup bench-ik
	cmake -S bench/ik -B build/bench-ik -G Ninja >/dev/null
	cmake --build build/bench-ik
	.venv-peers/bin/python bench/report.py --cpp build/bench/diffkin_bench --python .venv-peers/bin/python --ik build/bench-ik/ik_bench

# Inverse kinematics on 10,000 targets a robot against KDL, roboticstoolbox and TRAC-IK;
# rewrites the inverse-kinematics section of docs/performance.md (make bench runs it too).
bench-ik:
	scripts/setup bench-ik
	cmake -S bench/ik -B build/bench-ik -G Ninja >/dev/null
	cmake --build build/bench-ik
	.venv-peers/bin/python bench/report.py --ik build/bench-ik/ik_bench --ik-only

# Every link's Jacobian against Pinocchio and MuJoCo, and fk_jacobian against Pinocchio (C++ and
# Python); rewrites the frames section of docs/performance.md (bench/report.py keeps it).
bench-frames:
	scripts/setup bench
	$(BENCH_CONFIGURE)
	cmake --build build/bench --target diffkin_bench
	.venv-peers/bin/python bench/frames.py --cpp build/bench/diffkin_bench --page

# dk.sweep's tests alone (make test-python, in make test, runs them with the rest).
test-sweep: setup
	$(PYTHON) -m pytest -q python/tests/test_sweep.py

# Rewrites the sweep section of docs/performance.md (bench/report.py keeps it); about 20
# minutes on two cores, most of it the 10^8 runs.
bench-sweep: setup
	$(PYTHON) bench/sweep.py --page

# The MATLAB/Octave section of docs/performance.md alone, beside this checkout's Python call.
bench-octave:
	scripts/setup python
	scripts/setup octave
	$(PYTHON) bench/report.py --octave-only

vectors:
	scripts/setup peers
	.venv-peers/bin/python spec/generate_vectors.py
	.venv-peers/bin/python spec/generate_analysis_vectors.py
	.venv-peers/bin/python spec/generate_frame_vectors.py
	.venv-peers/bin/python spec/generate_long_chain_vectors.py
