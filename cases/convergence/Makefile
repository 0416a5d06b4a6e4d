# convergence: what accuracy costs in time. Runs cases/bumper-hole at several spacings and a
# few physics variants, then writes docs/accuracy-cost.md (table + PNG plot).
#   make -C cases/convergence                 all spacings and variants, then the report
#   make -C cases/convergence SPACINGS="0.8 0.6 0.4" QSPACINGS=   a subset
ROOT     := $(abspath ../..)
BIN      ?= $(ROOT)/build/bin
THREADS  ?= $(shell nproc)
SCENE    := $(ROOT)/cases/bumper-hole/scene.toml
SPACINGS ?= 0.8 0.6 0.4 0.3 0.2
# Finer spacings run as a quarter (symmetry planes x = 0 and y = 0 through the impact axis:
# a quarter of the particles and of the cost; docs/solver.md).
# At 0.2, 0.15 and 0.1 mm the 30 mm plate has an even number of sites across (150, 200, 300):
# there the quarter's lattice is the full model's, and q0.2 reproduces s0.2 to every digit
# (docs/accuracy-cost.md), so the quarter is the full result at a quarter of the cost.
QSPACINGS ?= 0.2 0.15 0.1
QUARTER  := --set run.symmetry=xy
# Physics variants, each against the default at VSPACING, run as quarters (hence VSPACING must
# be one of the spacings above where quarter and full coincide): name=overrides
VSPACING ?= 0.2
VARIANTS ?= epp jc-noas av-low av-high balsara
SET_epp      := --set physics.strength_model=elastic-perfectly-plastic
SET_jc-noas  := --set physics.artificial_stress=false
SET_av-low   := --set 'physics.artificial_viscosity={alpha=0.5,beta=1.0}'
SET_av-high  := --set 'physics.artificial_viscosity={alpha=2.5,beta=2.5}'
SET_balsara  := --set physics.viscosity_switch=balsara

# Lattice realisations (issue 27 item 7: the hole with its error bar): the full model at each of
# RSPACINGS with the particle arrangement changed, beside the cubic run of the spacing series
# (out/s<h>): the cubic lattice turned about the impact axis by 15, 30 and 45 degrees, hcp, and
# the relaxed glass. `make realisations` -> out/realisations.md.
RSPACINGS ?= 0.4 0.3 0.2
ARRANGEMENTS ?= rot15 rot30 rot45 hcp glass
SET_rot15 := --set discretization.lattice_rotation_deg=15
SET_rot30 := --set discretization.lattice_rotation_deg=30
SET_rot45 := --set discretization.lattice_rotation_deg=45
SET_hcp   := --set discretization.lattice=hcp
SET_glass := --set discretization.lattice=glass

SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
.PHONY: all report runs tools realisations
all: report

tools:
	@$(MAKE) --no-print-directory -C $(ROOT) build > build.log 2>&1 || { cat build.log; exit 1; }
	@rm -f build.log

SPACING_RUNS := $(foreach s,$(SPACINGS),out/s$(s)/metrics.json)
VARIANT_RUNS := $(foreach v,$(VARIANTS),out/v$(VSPACING)-$(v)/metrics.json)
QUARTER_RUNS := $(foreach s,$(QSPACINGS),out/q$(s)/metrics.json)

out/q%/metrics.json: $(SCENE) | tools
	$(MAKE) --no-print-directory -f $(ROOT)/cases/common.mk SCENE=$(SCENE) OUT=out/q$* \
	  SPACING="$* mm" THREADS=$(THREADS) NOBUILD=1 EXTRA_SETS="$(QUARTER)" out/q$*/metrics.json

out/s%/metrics.json: $(SCENE) | tools
	$(MAKE) --no-print-directory -f $(ROOT)/cases/common.mk SCENE=$(SCENE) OUT=out/s$* \
	  SPACING="$* mm" THREADS=$(THREADS) NOBUILD=1 out/s$*/metrics.json

out/v$(VSPACING)-%/metrics.json: $(SCENE) | tools
	$(MAKE) --no-print-directory -f $(ROOT)/cases/common.mk SCENE=$(SCENE) OUT=out/v$(VSPACING)-$* \
	  SPACING="$(VSPACING) mm" THREADS=$(THREADS) NOBUILD=1 EXTRA_SETS="$(QUARTER) $(SET_$*)" \
	  out/v$(VSPACING)-$*/metrics.json

runs: $(SPACING_RUNS) $(VARIANT_RUNS) $(QUARTER_RUNS)

# One rule per spacing and arrangement (two stems): out/r<h>-<arrangement>/metrics.json.
define realisation_rule
out/r$(1)-$(2)/metrics.json: $$(SCENE) | tools
	$$(MAKE) --no-print-directory -f $$(ROOT)/cases/common.mk SCENE=$$(SCENE) OUT=out/r$(1)-$(2) \
	  SPACING="$(1) mm" THREADS=$$(THREADS) NOBUILD=1 EXTRA_SETS="$$(SET_$(2))" out/r$(1)-$(2)/metrics.json
endef
$(foreach h,$(RSPACINGS),$(foreach a,$(ARRANGEMENTS),$(eval $(call realisation_rule,$(h),$(a)))))
REAL_RUNS := $(foreach h,$(RSPACINGS),out/s$(h)/metrics.json $(foreach a,$(ARRANGEMENTS),out/r$(h)-$(a)/metrics.json))

realisations: $(REAL_RUNS)
	python3 realisations.py --spacings "$(RSPACINGS)" --arrangements "cubic $(ARRANGEMENTS)" > out/realisations.md.tmp
	mv out/realisations.md.tmp out/realisations.md && cat out/realisations.md

report: runs
	python3 report.py --out $(ROOT)/docs/accuracy-cost.md --plot $(ROOT)/docs/accuracy-cost.png \
	  --bin $(BIN) --spacings "$(SPACINGS)" --qspacings "$(QSPACINGS)" --variants "$(VARIANTS)" --vspacing $(VSPACING)
