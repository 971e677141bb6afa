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
LMP_CPPFLAGS := -Isrc_ext -isystem $(GEN) -isystem $(LIGGGHTS_INC)

export OMPI_ALLOW_RUN_AS_ROOT := 1
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM := 1

LMP_SRC  := src_ext/main_unsat.cpp src_ext/unsat_register.cpp src_ext/fix_unsat_water.cpp src_ext/fix_unsat_bonds.cpp \
            src_ext/fix_membrane_flexible.cpp src_ext/fix_servo_haversine.cpp src_ext/fix_damping_local.cpp
LMP_OBJ  := $(patsubst src_ext/%.cpp,$(OBJ)/%.o,$(LMP_SRC))
KTEST_SRC := $(wildcard tests/kernel/*.cpp)

.PHONY: all deps venv test test-kernel test-python run study bench specimens clean distclean

all: $(BUILD)/lmp_unsat $(BUILD)/unsat-bridge

deps: $(BUILD)/.deps-apt

$(BUILD)/.deps-apt: tools/ensure-apt.sh
	@mkdir -p $(BUILD)
	tools/ensure-apt.sh $(APT_PACKAGES)
	@touch $@

venv: $(BUILD)/.deps-apt
	@tools/ensure-venv.sh $(VENV)

# style_*.h headers, as LIGGGHTS' Make.sh would generate them
$(GEN)/.stamp: tools/gen_styles.sh $(wildcard src_ext/*.h) | $(BUILD)/.deps-apt
	tools/gen_styles.sh $(LIGGGHTS_INC) src_ext $(GEN)
	@touch $@

$(OBJ)/%.o: src_ext/%.cpp $(GEN)/.stamp
	@mkdir -p $(OBJ)
	$(MPICXX) $(CXXSTD) $(CXXFLAGS) $(WARN) $(LMP_CPPFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/lmp_unsat: $(LMP_OBJ)
	$(MPICXX) $(CXXFLAGS) -o $@ $^ -lliggghts

$(BUILD)/unsat-bridge: src_ext/unsat_bridge_cli.cpp src_ext/unsat_bridge.h | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra -Isrc_ext -o $@ $<

$(BUILD)/test_kernel: $(KTEST_SRC) $(wildcard src_ext/unsat_*.h) | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra -Isrc_ext -o $@ $(KTEST_SRC) -lgtest -lgtest_main -pthread

test-kernel: $(BUILD)/test_kernel
	$(BUILD)/test_kernel

test-python: all venv
	$(VENV)/bin/python -m pytest tests

# the 25 slowest tests are listed at the end (where the suite's time goes)
test: all venv $(BUILD)/test_kernel
	$(BUILD)/test_kernel
	$(VENV)/bin/python -m pytest tests --durations=25

run: all venv
	$(VENV)/bin/unsatpost run --np $(NP) --out results

# the paper-scale study (hours per case: a cluster job); SLURM=1 writes a Slurm job array instead
SLURM ?= 0
study: all venv
	$(VENV)/bin/unsatpost study --np $(NP) --out study $(if $(filter 1,$(SLURM)),--slurm,)

# benchmarks (not tests): bench/results/bench.{csv,md,json,png}; BENCH_ARGS=--quick for a smoke run
bench: all venv $(BUILD)/kernel_floor specimens
	$(VENV)/bin/python bench/run_bench.py --np $(NP) $(BENCH_ARGS)

# the kernel's own cost per bridge (the floor of any implementation; docs/performance.md)
$(BUILD)/kernel_floor: bench/kernel_floor.cpp $(wildcard src_ext/unsat_*.h) | $(BUILD)/.deps-apt
	$(CXX) $(CXXSTD) $(CXXFLAGS) $(WARN) -Wextra -Isrc_ext -o $@ $<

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

-include $(wildcard $(OBJ)/*.d)
