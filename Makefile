# dronegen: the front door.
#   make            regenerate the IR, build, print the hover linearization, run hover-recovery
#   make test       every check CI runs (format, lints, Rust and Python tests, IR freshness, no_std build, docs), all to the end, then the list of what failed
#   make generate   re-derive the model (CasADi) into generated/ir/*.json and crates/bench/casadi/*.{c,h}, crates/bench/wrenfold/*.rs
#   make snapshots  after a model edit: re-derive if stale, accept the snapshots (symbolic view, generated Rust), redraw docs/flip.svg, print what moved
#   make bench      criterion benchmarks of the generated code against its anchors (CasADi C, wrenfold, AD, finite differences), one table
#   make python     build the Python package `dronegen` (crates/python, maturin, release) into the project's .venv
#   make capi-header regenerate the C library's per-model functions and its header (crates/capi, cbindgen)
#   make embedded   the f32 models and CasADi's float C on an emulated Cortex-M4F (QEMU mps2-an386): results checked against the host's, flash, stack, instructions per call, the TinyMPC solve

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := all

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
CARGO ?= cargo
# A fresh build of the large generated crate takes several times longer
# with incremental compilation (its caches of many small codegen units), so
# the Makefile's builds go without it; `cargo` run by hand keeps the
# profile's default, and `make test CARGO_INCREMENTAL=1` turns it back on.
export CARGO_INCREMENTAL ?= 0
OUT ?= $(or $(CARGO_TARGET_DIR),target)/dronegen

.PHONY: all venv python generate snapshots build demo test test-rust test-python check-ir lint nostd docs bench bench-sincos figures clean
.PHONY: embedded embedded-packages

all: generate build demo

# The Python venv with CasADi (build-time only); rebuilt when the pins change.
$(VENV)/.installed: codegen/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r codegen/requirements.txt
	touch $@

venv: $(VENV)/.installed

# The Python package, built by maturin (release) and installed into the venv;
# `make test` runs its pytest suite on the extension `cargo test` builds
# (crates/python/tests/pytest.rs), without this step.
python: venv
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --release --quiet -m crates/python/Cargo.toml

generate: venv
	$(PY) codegen/export.py --out generated/ir
	$(PY) codegen/export_c.py --out crates/bench/casadi
	$(PY) codegen/export_wrenfold.py --out crates/bench/wrenfold

# Accept the snapshots after a model edit, without cargo-insta: re-derive when
# the committed IR is stale, then run only the snapshot tests, so that a numeric
# cross-check failing after a deliberate edit does not stop them; redraw the
# README's figure (the flip moves with the model); then show which snapshots
# moved (review them with `git diff -- tests/tests/snapshots`).
# The venv is ready by then, so the inner make takes it as it is (`-o`).
snapshots: venv
	$(PY) codegen/export.py --check generated/ir || $(MAKE) -o $(VENV)/.installed generate
	INSTA_UPDATE=always $(CARGO) test -p dronegen-tests --test suite -- symbolic:: snapshots::
	$(MAKE) --no-print-directory figures
	@git diff --stat -- tests/tests/snapshots docs/flip.svg
	@git ls-files --others --exclude-standard -- tests/tests/snapshots | sed 's/^/ new: /'

# The CLI through cargo, so that CARGO_TARGET_DIR (wherever the build lands) is respected.
DRONEGEN := $(CARGO) run --release --quiet -p dronegen-cli --

build:
	$(CARGO) build --release -p dronegen-cli

demo: build
	mkdir -p $(OUT)
	@echo "== hover linearization of the default airframe =="
	$(DRONEGEN) linearize quadrotor
	@echo "== closed-loop hover-recovery =="
	$(DRONEGEN) simulate --scenario hover-recovery --duration 10 \
		--out $(OUT)/hover-recovery.csv --plot $(OUT)/hover-recovery.svg
	@echo "wrote $(OUT)/hover-recovery.csv and $(OUT)/hover-recovery.svg"

# The Python stage checks the IR with the `dronegen-ir-check` the Rust stage
# built before it (IR_CHECK_BIN), instead of building it again.
# Every stage runs to the end, whatever failed before it (`make -k`; the Rust
# tests with `--no-fail-fast`, pytest always runs all), each logged to
# $(TEST_LOGS)/STAGE.log; then one list of what failed: the stages, the
# cargo test targets, the Rust tests and the Python tests.
# Two lanes, as the Python stages are single-threaded and use no cargo: the
# cargo stages one after the other; beside them check-ir from the start, and
# test-python once test-rust has built the checker. The Python stages' output
# goes to their logs only, and is printed after the cargo stages'.
TEST_STAGES := lint test-rust nostd docs test-python check-ir
TEST_LOGS := $(OUT)/test-logs
STAGE := $(MAKE) -k --no-print-directory -o $(VENV)/.installed \
	IR_CHECK_BIN=$(abspath $(or $(CARGO_TARGET_DIR),target))/debug/dronegen-ir-check

test: venv
	@rm -rf $(TEST_LOGS) && mkdir -p $(TEST_LOGS)
	@status=0; \
	  $(STAGE) check-ir > /dev/null 2>&1 & ir=$$!; \
	  $(STAGE) lint test-rust || status=$$?; \
	  $(STAGE) test-python > /dev/null 2>&1 & py=$$!; \
	  $(STAGE) nostd docs || status=$$?; \
	  wait $$py || status=$$?; wait $$ir || status=$$?; \
	  cat $(TEST_LOGS)/test-python.log $(TEST_LOGS)/check-ir.log; \
	  $(PYTHON) tests/failures.py $(TEST_LOGS) $(TEST_STAGES); exit $$status

# One stage: its commands' output to the terminal and to $(TEST_LOGS)/STAGE.log,
# and STAGE.failed beside it when a command fails.
logged = mkdir -p $(TEST_LOGS) && rm -f $(TEST_LOGS)/$(1).failed && \
	{ { $(2); } 2>&1 | tee $(TEST_LOGS)/$(1).log || { touch $(TEST_LOGS)/$(1).failed; exit 1; }; }

# The stages build with the test profile, so that the host artifacts they
# share (build scripts, the emitter they run, proc macros) are built once.
lint:
	@$(call logged,lint,s=0; $(CARGO) fmt --all --check || s=1; $(CARGO) clippy --profile test --workspace --all-targets -- -D warnings || s=1; exit $$s)

test-rust:
	@$(call logged,test-rust,CI=true $(CARGO) test --workspace --no-fail-fast)

# The no_std + libm build of the generated crate, f32 path and every
# airframe included, as a flight controller would build it (release), with
# the optimized LLVM IR of examples/f32_probe.rs, in which
# tests/no_double.py finds no f64 operation reachable from the f32 path.
PROBE_DIR := $(or $(CARGO_TARGET_DIR),target)/release/examples
nostd:
	@$(call logged,nostd,rm -f $(PROBE_DIR)/f32_probe-*.ll && \
	  $(CARGO) rustc --release -p drone-dynamics --example f32_probe \
	    --no-default-features --features 'libm f32' -- --emit=llvm-ir && \
	  $(PYTHON) tests/no_double.py --self-test && \
	  $(PYTHON) tests/no_double.py $(PROBE_DIR)/f32_probe-*.ll)

docs:
	@$(call logged,docs,RUSTDOCFLAGS="-D warnings" $(CARGO) doc --profile test --workspace --no-deps)

test-python: venv
	@$(call logged,test-python,$(if $(IR_CHECK_BIN),DRONEGEN_IR_CHECK=$(IR_CHECK_BIN)) $(PY) -m pytest -q -rf codegen/tests)

# The committed IR (and CasADi's C of the benchmark anchor) must be what the derivation emits today.
check-ir: venv
	@$(call logged,check-ir,s=0; $(PY) codegen/export.py --check generated/ir || s=1; \
	  $(PY) codegen/export_c.py --check crates/bench/casadi || s=1; \
	  $(PY) codegen/export_wrenfold.py --check crates/bench/wrenfold || s=1; exit $$s)

# The README's figure, drawn by the CLI (crates/cli/tests/suite/flight.rs checks it is fresh).
figures:
	mkdir -p $(OUT)
	$(DRONEGEN) simulate --model quadrotor_quat --scenario flip --duration 4 \
		--out $(OUT)/flip.csv --plot docs/flip.svg

# Speed is measured here, never in tests: one criterion run, anchors side by side,
# then one table of the medians. Shorter runs: make bench BENCH_ARGS="--warm-up-time 1 --measurement-time 2"
# The batch row vectorises 2 wide on the x86-64 baseline (SSE2), 4 wide with AVX2; to measure that
# (CasADi's C then gets the same -march):
#   CARGO_TARGET_DIR=target/x86-64-v3 RUSTFLAGS="-C target-cpu=x86-64-v3" make bench
BENCH_ARGS ?=
bench: python
	$(CARGO) bench -p dronegen-bench --bench anchors -- $(BENCH_ARGS)
	$(CARGO) run --quiet -p dronegen-bench --bin bench_table
	$(PY) crates/python/bench/bench_python.py

# The sine/cosine pair of crates/sincos against std's and libm's.
bench-sincos:
	$(CARGO) bench -p dronegen-bench --bench sincos -- $(BENCH_ARGS)

# The firmware (crates/firmware, a workspace of its own) for the Cortex-M4F,
# built by Debian's Rust (rustc-web, cargo-web) with `core` from its source
# (rust-web-src), linked by arm-none-eabi-gcc with newlib's libm, run in
# QEMU's mps2-an386 under `-icount shift=0` (1 ns per instruction, what the
# instruction counter reads) with a time limit; then the host check
# (`src/bin/check`, the same Debian toolchain) compares its results with the
# host's f32 results and prints the table (also in $(OUT)/embedded.md).
# The MPC's design is made on the host first (crates/mpc/examples/firmware_design.rs).
EMBEDDED_PACKAGES := rustc-web cargo-web rust-web-src qemu-system-arm gcc-arm-none-eabi libnewlib-arm-none-eabi
DEB_RUSTC = $(shell dpkg -L rustc-web 2>/dev/null | grep '/bin/rustc$$' | head -n 1)
DEB_CARGO = $(shell dpkg -L cargo-web 2>/dev/null | grep '/bin/cargo$$' | head -n 1)
FIRMWARE_TARGET := $(abspath $(or $(CARGO_TARGET_DIR),target))/firmware
FIRMWARE_ELF := $(FIRMWARE_TARGET)/thumbv7em-none-eabihf/release/firmware
FIRMWARE_CARGO = cd crates/firmware && RUSTC=$(DEB_RUSTC) RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=$(FIRMWARE_TARGET) \
	DRONEGEN_MPC_DESIGN=$(abspath $(OUT))/mpc_design.rs $(DEB_CARGO)
QEMU_TIMEOUT ?= 300

embedded:
	@missing=""; \
	  for p in $(EMBEDDED_PACKAGES); do \
	    dpkg-query -W -f='$${Status}' $$p 2> /dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	  done; \
	  if [ -n "$$missing" ]; then \
	    echo "make embedded needs Debian packages; install them with:"; \
	    echo "  apt-get install -y --no-install-recommends$$missing"; exit 1; fi
	@test -x "$(DEB_RUSTC)" -a -x "$(DEB_CARGO)" || { echo "rustc-web's rustc or cargo-web's cargo not found"; exit 1; }
	mkdir -p $(OUT)
	$(CARGO) run --quiet --profile test -p dronegen-mpc --example firmware_design -- $(abspath $(OUT))/mpc_design.rs
	$(FIRMWARE_CARGO) build --release -Zbuild-std=core -Zbuild-std-features=compiler-builtins-mem \
	  --target thumbv7em-none-eabihf --features target --bin firmware
	$(FIRMWARE_CARGO) build --release --features host --bin check
	@status=0; timeout $(QEMU_TIMEOUT) qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none \
	  -serial none -semihosting-config enable=on,target=native -icount shift=0,align=off \
	  -kernel $(FIRMWARE_ELF) > $(OUT)/firmware.txt || status=$$?; \
	  if [ $$status -ne 0 ]; then \
	    echo "the firmware failed in QEMU (exit $$status, 124: over $(QEMU_TIMEOUT) s); its output ends with:"; \
	    tail -n 5 $(OUT)/firmware.txt; exit 1; fi; \
	  echo "ran the firmware in qemu-system-arm -M mps2-an386: $(OUT)/firmware.txt"
	$(FIRMWARE_TARGET)/release/check $(OUT)/firmware.txt $(FIRMWARE_ELF) | tee $(OUT)/embedded.md

# The packages, for .ci/run to install.
embedded-packages:
	@echo $(EMBEDDED_PACKAGES)

# The C library's per-model functions (crates/capi/src/models.rs) and its
# header (crates/capi/include/dronegen.h, cbindgen), from the registry of the
# generated crate; `make test` fails when they are stale (it checks the
# header by the digests on its second line, without compiling cbindgen).
.PHONY: capi-header
capi-header:
	$(CARGO) run --quiet --profile test -p dronegen-capi-gen --features cbindgen

clean:
	$(CARGO) clean
	rm -rf $(VENV)
