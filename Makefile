# TLSPH plugin: user entry points. Everything is set up on first use (as root on Debian:
# apt packages, the pypi venv and the Debian LAMMPS build, cached in $(TLSPH_CACHE)).
TLSPH_CACHE ?= $(HOME)/.cache/tlsph
export TLSPH_CACHE
HOSTS_ENV := $(TLSPH_CACHE)/hosts.env
CTEST_FLAGS ?= --output-on-failure

.PHONY: all hosts build build-pypi build-debian test test-pypi test-debian demo bench accuracy sanitize stability clean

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

# accuracy versus cost: every scene and knob (about 90 runs, 2 at a time; tens of minutes
# on 2 cores), build/accuracy/summary.json, then doc/accuracy-cost.md and its plots
ACCURACY_JOBS ?= 2
accuracy: build-pypi
	$(TLSPH_CACHE)/venv-pypi/bin/python bench/accuracy.py --jobs $(ACCURACY_JOBS)
	$(TLSPH_CACHE)/venv-pypi/bin/python bench/accuracy.py --write-doc

# ASan + UBSan build (build/sanitize-pypi): GoogleTest, fuzz.stl and a 200-step forging-like
# prefix on 1 and 2 ranks, clean or failing (doc/stability.md); SANITIZE_HOST=debian for the other
SANITIZE_HOST ?= pypi
sanitize: $(HOSTS_ENV)
	tools/sanitize.sh $(SANITIZE_HOST)

# the stability suite in full (long) mode on 1 and 2 ranks (the bad-input catalogue too), with the four forging cases over
# their whole stroke (2 ranks, about an hour on 2 cores); numbers in build/stability/summary.json
# and build/forging/CASE-quick/summary.json, tables in doc/stability.md. Both hosts are built:
# the catalogue reads a restart file that the other host's LAMMPS wrote
stability: build
	@rc=0; TLSPH_STABILITY_FULL=1 TLSPH_HOST=pypi TLSPH_BUILD_DIR=$(CURDIR)/build/pypi \
	  $(TLSPH_CACHE)/venv-pypi/bin/python -m pytest -q -rxX unittest/python/test_stability.py \
	  unittest/python/test_bad_input.py unittest/python/test_kill_restart.py \
	  unittest/python/test_ranks.py || rc=1; \
	TLSPH_BAD_INPUT_RANKS=2 TLSPH_HOST=pypi TLSPH_BUILD_DIR=$(CURDIR)/build/pypi \
	  $(TLSPH_CACHE)/venv-pypi/bin/python -m pytest -q unittest/python/test_bad_input.py || rc=1; \
	$(TLSPH_CACHE)/venv-pypi/bin/python tools/stability_doc.py; exit $$rc

clean:
	rm -rf build
