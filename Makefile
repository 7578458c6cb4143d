# TLSPH plugin: user entry points. Everything is set up on first use (as root on Debian:
# apt packages, the pypi venv and the Debian LAMMPS build, cached in $(TLSPH_CACHE)).
TLSPH_CACHE ?= $(HOME)/.cache/tlsph
export TLSPH_CACHE
HOSTS_ENV := $(TLSPH_CACHE)/hosts.env
CTEST_FLAGS ?= --output-on-failure

.PHONY: all hosts build build-pypi build-debian test test-pypi test-debian demo bench clean

all: build

$(HOSTS_ENV): tools/setup-hosts.sh tools/requirements-pypi.txt
	tools/setup-hosts.sh pypi debian

hosts: $(HOSTS_ENV)

build-pypi: $(HOSTS_ENV)
	tools/build-plugin.sh pypi
build-debian: $(HOSTS_ENV)
	tools/build-plugin.sh debian
build: build-pypi build-debian

# every test (GoogleTest and pytest, 1 and 2 MPI ranks) on both hosts
test: build
	@rc=0; for h in pypi debian; do \
	  echo "=== tests on host $$h ==="; \
	  ctest --test-dir build/$$h $(CTEST_FLAGS) || rc=1; \
	done; exit $$rc
test-pypi: build-pypi
	ctest --test-dir build/pypi $(CTEST_FLAGS)
test-debian: build-debian
	ctest --test-dir build/debian $(CTEST_FLAGS)

demo: build-pypi
	tools/demo.sh

bench: build
	tools/bench.sh

clean:
	rm -rf build
