# ropenet — the commands a user needs (README "Quick start"):
#   make demo   set up, build Release, run the built-in demo object into out/demo, and take a
#               screenshot of its report page (out/demo/report.png)
#   make test   set up, build Release, run the whole test suite through ctest (every tier)
#   make check  set up, build Release, run the quick unit tier alone (ctest -L unit)
# Set-up installs missing Debian packages with apt-get (as root; skipped quickly when present).

BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

# Debian 12 packages the build and the tests need (chromium: the report page's browser test).
DEB_PACKAGES := cmake g++ make ccache pkg-config \
  libeigen3-dev libcgal-dev libboost-dev libgmp-dev libmpfr-dev \
  libembree-dev libglpk-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev \
  chromium
# node (18 or newer) and npm build the report page (viewer/). Any node with its npm will do; a
# NodeSource nodejs brings its own npm and conflicts with Debian's npm package, so Debian's
# nodejs and npm are installed only when the commands are missing, not when the packages are.
NODE_PACKAGES := $(if $(shell command -v node 2>/dev/null),,nodejs) $(if $(shell command -v npm 2>/dev/null),,npm)

.PHONY: demo test check sanitize deps build clean

# Exit 5 (the net written but marked not safe to lift, docs/cli.md) still has a report page.
demo: build
	./$(BUILD)/ropenet demo -o out/demo || [ $$? -eq 5 ]
	node viewer/screenshot.mjs out/demo/report.html out/demo/report.png

# Test tiers are ctest labels (tests/CMakeLists.txt): unit, corpus (every shared model and
# built-in object run once, then checked end to end), browser.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

check: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L unit

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (any report fails
# the test that triggered it), in its own build folder.
ASAN_BUILD ?= build-asan
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROPENET_SANITIZE=ON -DROPENET_BENCH=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS)

# Installs only what is missing; a machine that has everything pays one dpkg-query.
deps:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(DEB_PACKAGES) 2>/dev/null | \
	  awk '$$NF == "installed" {print $$1}' | sort > .deps-present; \
	  for p in $(DEB_PACKAGES); do grep -qx "$$p" .deps-present || echo "$$p"; done; rm -f .deps-present); \
	missing=$$(echo $$missing $(NODE_PACKAGES)); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:" $$missing; \
	  if [ "$$(id -u)" -ne 0 ]; then echo "run as root (or install them yourself): apt-get install $$missing"; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) out
