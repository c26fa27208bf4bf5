# frog.mk: the thesis' reference case (its Tables 5.1 and 5.2) on the labelled frog, through
# scripts/medmesh.mk, for each volume mesher present, with our figures beside the thesis'.
#
#   make -f scripts/frog.mk FROG=../shared/data/frog/frogtissue.mhd [TISSUES="spleen brain"]
#        [OUT=out/frog] [MESHERS="surf2tet vol2tet"] [MEDMESH_BIN=build/bin] [-j2] [VAR=value ...]
#
# Leaves OUT/frog.vdb, OUT/MESHER/TISSUE/ (every step's files and reports, see medmesh.mk) and
# OUT/results/table-5.1.md, table-5.2.md (RESULTS=dir elsewhere). vol2tet is skipped, with a
# notice, while its binary does not exist. medmesh.mk's parameters (DECIMATE_REDUCTION=...) pass on.
# OUT may not contain spaces (make cannot name such files); FROG and MEDMESH_BIN may.

FROG ?= ../shared/data/frog/frogtissue.mhd
OUT ?= out/frog
RESULTS ?= $(OUT)/results
TISSUES ?= brain eye_retina eye_white heart kidney l_intestine lung spleen
MEDMESH_BIN ?= $(if $(wildcard build/bin/surf2tet),build/bin)
MESHERS ?= surf2tet vol2tet
MEDMESH_PYTHON ?= /usr/bin/python3

# The thesis' tissues and their labels in frogtissue.mhd.
frog_label_brain = 2
frog_label_eye_retina = 4
frog_label_eye_white = 5
frog_label_heart = 6
frog_label_kidney = 8
frog_label_l_intestine = 9
frog_label_lung = 11
frog_label_spleen = 14

frog_scripts := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
frog_bin = $(if $(MEDMESH_BIN),$(MEDMESH_BIN)/,)
frog_has_tool = $(shell if [ -x "$(frog_bin)$1" ] || { [ -z "$(MEDMESH_BIN)" ] && command -v "$1" >/dev/null; }; then echo yes; fi)
frog_meshers := $(foreach m,$(MESHERS),$(if $(call frog_has_tool,$m),$m))
frog_skipped := $(filter-out $(frog_meshers),$(MESHERS))
frog_unknown := $(filter-out $(foreach t,$(TISSUES),$(if $(frog_label_$t),$t)),$(TISSUES))
ifneq ($(frog_unknown),)
$(error frog.mk: unknown tissue(s) $(frog_unknown); the thesis' tissues are brain eye_retina eye_white heart kidney l_intestine lung spleen)
endif
ifneq ($(words $(OUT)),1)
$(error frog.mk: OUT may not contain spaces ('$(OUT)'))
endif
# Wall time of the whole build: from reading this file to writing the tables.
frog_start := $(shell date +%s.%N)

# Variables given on the command line (DECIMATE_REDUCTION=0.8 ...) reach the sub-makes by
# themselves; these are the ones this file sets.
frog_vars = MEDMESH_BIN="$(MEDMESH_BIN)" VOLUME=$(OUT)/frog.vdb $(foreach t,$(TISSUES),LABEL_$t=$(frog_label_$t))

.PHONY: all tables $(addprefix mesh-,$(frog_meshers))
all: tables

$(OUT)/frog.vdb: $(if $(filter 1,$(words $(FROG))),$(FROG))
	@mkdir -p "$(@D)"
	@echo "frog: dcm2vol $(FROG)" >&2
	@"$(frog_bin)dcm2vol" "$(FROG)" --labels -o "$@" -q || { echo "frog: error: step dcm2vol failed for the frog volume ($(FROG))" >&2; exit 1; }

# One sub-make per mesher, so each has its own MESHER; their tissues run in parallel under -j.
$(addprefix mesh-,$(frog_meshers)): mesh-%: $(OUT)/frog.vdb
	@$(MAKE) --no-print-directory -f "$(frog_scripts)/medmesh.mk" MESHER=$* $(frog_vars) \
	  $(foreach t,$(TISSUES),$(OUT)/$*/$t/report.json) || { echo "frog: error: mesher $* failed (the step and tissue are named above)" >&2; exit 1; }

tables: $(addprefix mesh-,$(frog_meshers))
	$(if $(frog_skipped),@echo "frog: $(frog_skipped) skipped: no such tool$(if $(MEDMESH_BIN), in $(MEDMESH_BIN)) yet" >&2)
	@mkdir -p "$(RESULTS)"
	@"$(MEDMESH_PYTHON)" "$(frog_scripts)/frog_tables.py" --out "$(OUT)" --results "$(RESULTS)" --start $(frog_start) \
	  --meshers "$(frog_meshers)" --skipped "$(frog_skipped)" --tissues "$(TISSUES)" \
	  || { echo "frog: error: step tables failed" >&2; exit 1; }
	@echo "frog: tables in $(RESULTS)/table-5.1.md and $(RESULTS)/table-5.2.md" >&2
