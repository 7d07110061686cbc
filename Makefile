# Loftsman: the two commands of the README are `make demo` and `make test`.
# Each installs the Debian packages it lacks, configures once, builds incrementally.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=

.PHONY: all deps configure build demo test bench sanitize format format-check clean

all: build

deps:
	@bash scripts/install_deps.sh

$(BUILD)/build.ninja: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: $(BUILD)/build.ninja

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/bin/loftsman demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: deps
	@[ -f build-bench/build.ninja ] || cmake -S . -B build-bench -G Ninja \
	  -DCMAKE_BUILD_TYPE=Release -DLOFTSMAN_BENCH=ON
	cmake --build build-bench -j $(JOBS) --target loftsman_bench loftsman_hull_bench loftsman_star_curvature
	./build-bench/bin/loftsman_bench
	./build-bench/bin/loftsman_hull_bench

sanitize: deps
	@[ -f build-sanitize/build.ninja ] || cmake -S . -B build-sanitize -G Ninja \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLOFTSMAN_SANITIZE=ON
	cmake --build build-sanitize -j $(JOBS)
	cd build-sanitize && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

# Fails, naming the files, when a source is not formatted by the repository's .clang-format.
format-check: deps
	clang-format --dry-run --Werror $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf $(BUILD) build-sanitize build-bench
