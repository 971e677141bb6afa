# LIGGGHTS-Unsat -- build, test and run.  See README.md.
#   make          build build/lmp_unsat and build/unsat-bridge
#   make test     the whole test suite (installs what it needs)
#   make run      the main job on the embedded default case (NP ranks)
#   make bench    the benchmarks (bench/results/), not part of the tests
SHELL := /bin/bash
.DEFAULT_GOAL := all
.DELETE_ON_ERROR:

NP           ?= 2
BUILD        := build
GEN          := $(BUILD)/gen
OBJ          := $(BUILD)/obj
VENV         := .venv
LIGGGHTS_INC ?= /usr/include/liggghts
APT_PACKAGES := liggghts libliggghts-dev openmpi-bin libopenmpi-dev libgtest-dev g++ make
MPICXX       ?= mpicxx
CXX          ?= g++
CXXFLAGS     ?= -O2 -g
CXXSTD       := -std=c++17
WARN         := -Wall
# src_ext/kernel/: pure C++ (no LIGGGHTS, no MPI) -- compiled alone by the
# kernel check, the kernel tests and unsat-bridge with only its own folder on
# the include path; src_ext/liggghts/: the LIGGGHTS styles (adapters that call
# the kernels); src_ext/programs/: the executables' mains
KERNEL_CPPFLAGS := -Isrc_ext/kernel
LMP_CPPFLAGS := -Isrc_ext/liggghts $(KERNEL_CPPFLAGS) -isystem $(GEN) -isystem $(LIGGGHTS_INC)
KERNEL_H := $(wildcard src_ext/kernel/*.h)

export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1

LMP_SRC  := src_ext/programs/main_unsat.cpp $(wildcard src_ext/liggghts/*.cpp)
LMP_OBJ  := $(patsubst src_ext/%.cpp,$(OBJ)/%.o,$(LMP_SRC))
KTEST_SRC := $(wildcard tests/kernel/*.cpp)

.PHONY: all deps venv test test-kernel test-python run study bench specimens clean distclean

all: $(BUILD)/.kernel-check $(BUILD)/lmp_unsat $(BUILD)/unsat-bridge

# every kernel header compiles on its own without LIGGGHTS' or MPI's headers
$(BUILD)/.kernel-check: $(KERNEL_H) | $(BUILD)/.deps-apt
	@for h in $(KERNEL_H); do \
	  echo "#include \"$$(basename $$h)\"" | $(CXX) $(CXXSTD) $(WARN) $(KERNEL_CPPFLAGS) -fsyntax-only -x c++ - \
	    || { echo "$$h does not compile without LIGGGHTS (src_ext/kernel/ must not include it)"; exit 1; }; \
	done
	@touch $@

deps: $(BUILD)/.deps-apt

$(BUILD)/.deps-apt: tools/ensure-apt.sh
	@mkdir -p $(BUILD)
	tools/ensure-apt.sh $(APT_PACKAGES)
	@touch $@

venv: $(BUILD)/.deps-apt
	@tools/ensure-venv.sh $(VENV)

# style_*.h headers, as LIGGGHTS' Make.sh would generate them
$(GEN)/.stamp: tools/gen_styles.sh $(wildcard src_ext/liggghts/*.h) | $(BUILD)/.deps-apt
	tools/gen_styles.sh $(LIGGGHTS_INC) src_ext/liggghts $(GEN)
	@touch $@

# every object on every header of the project: the style headers reach the
# kernel through $(GEN), a system include directory, and -MMD leaves out
# whatever a system header includes
$(OBJ)/%.o: src_ext/%.cpp $(GEN)/.stamp $(KERNEL_H) $(wildcard src_ext/liggghts/*.h)
	@mkdir -p $(dir $@)
	$(MPICXX) $(CXXSTD) $(CXXFLAGS) $(WARN) $(LMP_CPPFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/lmp_unsat: $(LMP_OBJ)
	$(MPICXX) $(CXXFLAGS) -o $@ $^ -lliggghts

$(BUILD)/unsat-bridge: src_ext/programs/unsat_bridge_cli.cpp $(KERNEL_H) | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra $(KERNEL_CPPFLAGS) -o $@ $<

$(BUILD)/test_kernel: $(KTEST_SRC) $(KERNEL_H) | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra $(KERNEL_CPPFLAGS) -DUNSAT_SOURCE_DIR='"$(CURDIR)"' -o $@ $(KTEST_SRC) -lgtest -lgtest_main -pthread

test-kernel: $(BUILD)/test_kernel
	$(BUILD)/test_kernel

test-python: all venv
	$(VENV)/bin/python -m pytest tests

# the 25 slowest tests are listed at the end (where the suite's time goes)
test: all venv $(BUILD)/test_kernel
	$(BUILD)/test_kernel
	$(VENV)/bin/python -m pytest tests --durations=25

run: all venv
	$(VENV)/bin/unsatpost run --np $(NP) --out results --lmp $(BUILD)/lmp_unsat

# the paper-scale study (hours per case: a cluster job); SLURM=1 writes a Slurm job array instead
SLURM ?= 0
study: all venv
	$(VENV)/bin/unsatpost study --np $(NP) --out study --lmp $(BUILD)/lmp_unsat $(if $(filter 1,$(SLURM)),--slurm,)

# benchmarks (not tests): bench/results/bench.{csv,md,json,png}; BENCH_ARGS=--quick for a smoke run
bench: all venv $(BUILD)/kernel_floor specimens
	$(VENV)/bin/python bench/run_bench.py --np $(NP) $(BENCH_ARGS)

# the kernel's own cost per bridge (the floor of any implementation; docs/performance.md)
$(BUILD)/kernel_floor: bench/kernel_floor.cpp $(KERNEL_H) | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra $(KERNEL_CPPFLAGS) -o $@ $<

# shipped specimens, unpacked for the decks (inputs/specimens/; docs/rig.md Sec. 8):
#   mpirun -np 2 build/lmp_unsat -in inputs/mr_test.in -var specimen build/specimens/paper_gap_20k.data ...
SPECIMENS := $(patsubst inputs/specimens/%.data.gz,$(BUILD)/specimens/%.data,$(wildcard inputs/specimens/*.data.gz))
specimens: $(SPECIMENS)

$(BUILD)/specimens/%.data: inputs/specimens/%.data.gz
	mkdir -p $(dir $@)
	gunzip -c $< > $@
	cp inputs/specimens/$*.json $(dir $@)

clean:
	rm -rf $(BUILD)

distclean: clean
	rm -rf $(VENV) results

-include $(wildcard $(OBJ)/*/*.d)
