# Shared pipeline of every case: foamgen -> sphsolve -> sphpost, each step only when its
# inputs changed. A case Makefile sets CASE_SETS (extra --set options) and includes this file.
#   make                       run the case (out/metrics.json)
#   make SPACING="0.2 mm"      override the lattice spacing
#   make THREADS=2             threads of sphsolve (per MPI rank)
#   make RANKS=4               run sphsolve on 4 MPI ranks (mpirun -np 4; docs/mpi.md)
#   make vtk / pictures        ParaView series (out/vtk/series.pvd) and PNG pictures (out/pictures)
#   make clean
ROOT     := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
BIN      ?= $(ROOT)/build/bin
OUT      ?= out
SCENE    ?= scene.toml
THREADS  ?= $(shell nproc)
SPACING  ?=
RANKS    ?= 1
MPIRUN   ?= mpirun
LAUNCH   := $(if $(filter-out 1,$(RANKS)),$(MPIRUN) -np $(RANKS))
SETS     := $(CASE_SETS) $(if $(SPACING),--set 'discretization.spacing=$(SPACING)') $(EXTRA_SETS)

SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
.PHONY: all tools vtk pictures clean FORCE
all: $(OUT)/metrics.json

# The tools are brought up to date first (a no-op when built); NOBUILD=1 skips this.
tools:
ifndef NOBUILD
	@$(MAKE) --no-print-directory -C $(ROOT) build > $(OUT).build.log 2>&1 || { cat $(OUT).build.log; exit 1; }
	@rm -f $(OUT).build.log
endif
$(BIN)/foamgen $(BIN)/sphsolve $(BIN)/sphpost: tools

# The settings stamp changes only when the overrides change, so a new SPACING reruns the chain.
$(OUT)/settings: FORCE
	@mkdir -p $(OUT)
	@echo '$(SETS)' | cmp -s - $@ || echo '$(SETS)' > $@

$(OUT)/particles.h5: $(SCENE) $(OUT)/settings | $(BIN)/foamgen
	$(BIN)/foamgen $(SCENE) -o $@ $(SETS) 2>&1 | tee $(OUT)/log.foamgen

# A run killed half-way continues from its last checkpoint (unless the particles are newer).
$(OUT)/run/final.h5: $(OUT)/particles.h5 $(SCENE) | $(BIN)/sphsolve
	@if [ -f $(OUT)/run/checkpoint.h5 ] && [ $(OUT)/run/checkpoint.h5 -nt $(OUT)/particles.h5 ] \
	    && [ ! -f $(OUT)/run/final.h5 ]; then \
	  echo "sphsolve: continuing from $(OUT)/run/checkpoint.h5"; \
	  /usr/bin/time -v -o $(OUT)/time.sphsolve $(LAUNCH) $(BIN)/sphsolve $(SCENE) $(OUT)/particles.h5 -o $(OUT)/run --threads $(THREADS) --restart $(SETS); \
	else \
	  rm -rf $(OUT)/run; \
	  /usr/bin/time -v -o $(OUT)/time.sphsolve $(LAUNCH) $(BIN)/sphsolve $(SCENE) $(OUT)/particles.h5 -o $(OUT)/run --threads $(THREADS) $(SETS); \
	fi 2>&1 | tee $(OUT)/log.sphsolve; test -f $@

$(OUT)/metrics.json: $(OUT)/run/final.h5 | $(BIN)/sphpost
	$(BIN)/sphpost metrics $(SCENE) $(OUT)/run -o $@ $(SETS) 2>&1 | tee $(OUT)/log.sphpost

vtk: $(OUT)/run/final.h5
	$(BIN)/sphpost vtk $(OUT)/run -o $(OUT)/vtk

pictures: $(OUT)/run/final.h5
	$(BIN)/sphpost picture $(OUT)/run -o $(OUT)/pictures $(SETS)

clean:
	rm -rf $(OUT)
