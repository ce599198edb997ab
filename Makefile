# turnlab: `make demo` and `make test` each install what is missing, configure, build and run.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
SANITIZE_DIR ?= build-sanitize
FUZZ_SECONDS ?= 60
# ctest -E pattern of the tests left out under the sanitizers (docs/reliability.md says why)
SANITIZE_EXCLUDE ?= ^scripts_install$$

.PHONY: all deps configure build demo test bench package format format-check clean \
	sanitize-build sanitize fuzz

all: build

deps:
	./scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j$(JOBS)

demo: build
	./$(BUILD_DIR)/app/turnlab demo

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j$(JOBS)

bench: build
	./scripts/run-benchmarks.sh $(BUILD_DIR)

package: build  # a .deb of the installed files (docs/plugins.md)
	cmake --build $(BUILD_DIR) --target package

# One clang build with AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage
# serves make sanitize (the test suite) and make fuzz (scripts/run-fuzzers.sh).
sanitize-build: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
		-DTURNLAB_SANITIZE=ON -DTURNLAB_FUZZ=ON -DTURNLAB_BUILD_BENCH=OFF \
		-DTURNLAB_BUILD_PYTHON=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_DIR) -j$(JOBS)

sanitize: sanitize-build
	LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp \
		UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j$(JOBS) -E '$(SANITIZE_EXCLUDE)'

fuzz: sanitize-build
	./scripts/run-fuzzers.sh $(SANITIZE_DIR) $(FUZZ_SECONDS)

format:
	git ls-files '*.h' '*.cpp' | xargs clang-format -i

format-check:
	git ls-files '*.h' '*.cpp' | xargs clang-format --dry-run -Werror

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR)
