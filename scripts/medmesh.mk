# medmesh.mk: the thesis pipeline (its Fig. 5.1) as pattern rules, for one or many tissues:
#
#   volume.vdb -> volseg -> seg.vdb -> vol2surf -> mc.ply -> surfdecimate -> dec.ply
#     -> surfsmooth -> smooth.ply -> surf2tet -> mesh.node/.ele/.face/.vtk
#     -> tetquality -> tetquality.json, hausdorff (final surface to mc.ply) -> hausdorff.json
#     -> report.json (every step's report, wall time and peak memory)
#
# Include it and name what to build; each tissue is a folder DIR/TISSUE, so `make -j` over many
# tissues never shares an intermediate file:
#
#   include scripts/medmesh.mk
#   VOLUME = frog.vdb                  # the volume every tissue is cut from (or VOLUME_<tissue>)
#   LABEL_spleen = 14                  # a label of it (volseg --label) ...
#   SELECT_liver = --threshold 475:750 --keep-largest   # ... or any volseg selection steps
#   all: out/spleen/report.json out/liver/report.json
#
# Every parameter below is a variable with the thesis' reference value (Appendix VIII) as default;
# set it on the command line (make DECIMATE_REDUCTION=0.8) or before the include. Targets, the
# volume and OUT may not contain spaces (make cannot name such files); MEDMESH_BIN may.

MEDMESH_BIN ?=
# Steps that can be switched off, as in the thesis' experiment.tcl: on | off
DECIMATE ?= on
SMOOTH ?= on
HAUSDORFF ?= on
# Volume steps (volseg), applied after the selection in the thesis' order; empty = off.
ISLANDS ?=
SHRINK ?=
GAUSSIAN ?=
SEGMENT_STEPS ?=
# Isosurface: vol2surf --iso (empty: half way on the 0/255 mask), --method mc|vdb; --pad closes
# surfaces at the volume border.
ISO ?=
MC_METHOD ?= mc
PAD ?= on
# vtkDecimatePro, target reduction 0.6, PreserveTopology on.
DECIMATE_REDUCTION ?= 0.6
DECIMATE_METHOD ?= pro
DECIMATE_PRESERVE_TOPOLOGY ?= on
DECIMATE_ARGS ?=
# vtkSmoothPolyDataFilter: 10 iterations, relaxation 0.01, feature angle 60, feature-edge and
# boundary smoothing off, convergence 0.
SMOOTH_METHOD ?= laplace
SMOOTH_ITERATIONS ?= 10
SMOOTH_LAMBDA ?= 0.01
FEATURE_ANGLE ?= 60
SMOOTH_ARGS ?=
# Volume mesher: surf2tet (TetGen on the surface, the thesis' way) or vol2tet (straight from the
# volume; its own surface is OUT.surf.ply).
MESHER ?= surf2tet
TETGEN_SWITCHES ?= pq1.414
SURF2TET_ARGS ?=
VOL2TET_ARGS ?=
# Solver deck (tet2fem): FE_FORMAT=inp|bdf|cdb|msh|feb|vtu|mesh also writes DIR/TISSUE/mesh.<ext>
# (empty = none); FE_ORDER=1|2 its element order, with FE_ORDER=2 the boundary midside nodes on
# FE_SURFACE (a file of the tissue's folder, default mesh.surf.ply: the mesh's own surface, edges
# curved from its normals); FE_ARGS more tet2fem options (materials: --material L=E,NU[,RHO]).
FE_FORMAT ?=
FE_ORDER ?= 1
FE_SURFACE ?= mesh.surf.ply
FE_ARGS ?=
# Hausdorff samples per surface (0 = the tool's default) and quality-report extras.
HAUSDORFF_SAMPLES ?= 0
QUALITY_VTK ?= off
# Threads per tool (0 = all cores); under make -j the jobs share the cores anyway.
THREADS ?= 0
# Multi-material (MULTI=on): each folder is one conforming mesh of several labels of its volume:
# vol2surf --labels MULTI_LABELS (every label when empty; no volseg), the same surface steps,
# surf2tet --regions (a region per label, interfaces shared), and report.json and table.md with a
# row per tissue (scripts/multi_report.py: names from MULTI_NAMES "2=brain,14=spleen", the
# single-tissue chain's Hausdorff beside it from MULTI_SINGLE/TISSUE/hausdorff.json).
MULTI ?= off
# MULTI=on: surfsmooth brings each material to its voxel volume (--volumes with vol2surf's report:
# one normal offset per material, interfaces shared), as marching cubes loses volume on thin parts
# (a one-voxel vessel about 6%); off keeps the smoothed volumes. Needs SMOOTH=on.
MULTI_VOLUMES ?= on
MULTI_LABELS ?=
MULTI_NAMES ?=
MULTI_SINGLE ?=
# A folder of an earlier run with the same volume steps: seg.vdb and mc.ply are taken from
# BASE/TISSUE instead of being made again (the study's sweeps of later steps).
BASE ?=

medmesh_bin = $(if $(MEDMESH_BIN),$(MEDMESH_BIN)/,)
medmesh_scripts := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
MEDMESH_PYTHON ?= /usr/bin/python3
medmesh_on = $(filter on yes 1 true,$1)

# The tissue of a folder, its volume and its selection.
medmesh_tissue = $(notdir $1)
medmesh_volume = $(or $(VOLUME_$(call medmesh_tissue,$1)),$(VOLUME))
medmesh_select = $(or $(SELECT_$(call medmesh_tissue,$1)),$(if $(LABEL_$(call medmesh_tissue,$1)),--label $(LABEL_$(call medmesh_tissue,$1)),$(error medmesh.mk: tissue $(call medmesh_tissue,$1) has neither LABEL_$(call medmesh_tissue,$1) nor SELECT_$(call medmesh_tissue,$1))))

medmesh_volseg_steps = $(if $(ISLANDS),--islands-2d $(ISLANDS)) $(if $(SHRINK),--shrink $(SHRINK)) \
  $(if $(GAUSSIAN),--gaussian $(GAUSSIAN)) $(SEGMENT_STEPS)

# The surface handed to the mesher, after the steps that are on.
medmesh_decimated = $(if $(call medmesh_on,$(DECIMATE)),dec,mc)
medmesh_final = $(if $(call medmesh_on,$(SMOOTH)),smooth,$(medmesh_decimated))

# $(call medmesh_run,STEP,DIR,COMMAND...): runs COMMAND with its stdout (the --json report) in
# DIR/STEP.json and its stderr in DIR/STEP.log, wall time and peak memory in DIR/STEP.time.json
# (GNU time's KiB; tissue_report.py turns them into peak_memory_bytes);
# a failure names the step and the tissue, shows the end of the log and leaves no report.
define medmesh_run
{ /usr/bin/time -f '{"wall_seconds": %e, "max_rss_kib": %M}' -o "$2/$1.time.tmp" $3 >"$2/$1.json.tmp" 2>"$2/$1.log" \
  && mv -f "$2/$1.json.tmp" "$2/$1.json" && mv -f "$2/$1.time.tmp" "$2/$1.time.json"; } \
|| { echo "medmesh: error: step $1 failed for tissue $(call medmesh_tissue,$2) (log: $2/$1.log)" >&2; \
     grep -v '^Command exited' "$2/$1.log" | tail -n 3 | sed 's/^/  /' >&2; rm -f "$2/$1.json.tmp" "$2/$1.time.tmp"; exit 1; }
endef

.SECONDEXPANSION:
.DELETE_ON_ERROR:

ifneq ($(call medmesh_on,$(MULTI)),)
%/mc.ply: $$(call medmesh_volume,$$*)
	@mkdir -p "$(@D)"
	@echo "medmesh: vol2surf $(call medmesh_tissue,$*) (labels $(or $(MULTI_LABELS),all))" >&2
	@$(call medmesh_run,vol2surf,$*,"$(medmesh_bin)vol2surf" "$<" $(if $(MULTI_LABELS),--labels $(MULTI_LABELS),--all-labels) --threads $(THREADS) -o "$@" --json)
else ifeq ($(BASE),)
%/seg.vdb: $$(call medmesh_volume,$$*)
	@mkdir -p "$(@D)"
	@echo "medmesh: volseg $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,volseg,$*,"$(medmesh_bin)volseg" "$<" $(call medmesh_select,$*) $(medmesh_volseg_steps) --threads $(THREADS) -o "$@" --json)

%/mc.ply: %/seg.vdb
	@echo "medmesh: vol2surf $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,vol2surf,$*,"$(medmesh_bin)vol2surf" "$<" $(if $(ISO),--iso $(ISO)) --method $(MC_METHOD) $(if $(call medmesh_on,$(PAD)),--pad) --threads $(THREADS) -o "$@" --json)
else
# Hard links keep the earlier run's files and times (make then sees them as up to date). The
# earlier run's files are sources here, never remade (their shorter stem picks this empty rule).
$(BASE)/%/seg.vdb $(BASE)/%/mc.ply: ;
%/seg.vdb: $(BASE)/$$(notdir $$*)/seg.vdb
	@mkdir -p "$(@D)"
	@ln -f "$<" "$@" 2>/dev/null || cp -p "$<" "$@"
	@for f in volseg.json volseg.time.json; do ln -f "$(<D)/$$f" "$(@D)/$$f" 2>/dev/null || cp -p "$(<D)/$$f" "$(@D)/$$f"; done

%/mc.ply: $(BASE)/$$(notdir $$*)/mc.ply %/seg.vdb
	@ln -f "$<" "$@" 2>/dev/null || cp -p "$<" "$@"
	@for f in vol2surf.json vol2surf.time.json; do ln -f "$(<D)/$$f" "$(@D)/$$f" 2>/dev/null || cp -p "$(<D)/$$f" "$(@D)/$$f"; done
endif

%/dec.ply: %/mc.ply
	@echo "medmesh: surfdecimate $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,surfdecimate,$*,"$(medmesh_bin)surfdecimate" "$<" --method $(DECIMATE_METHOD) --reduction $(DECIMATE_REDUCTION) $(if $(call medmesh_on,$(DECIMATE_PRESERVE_TOPOLOGY)),--preserve-topology) $(DECIMATE_ARGS) --threads $(THREADS) -o "$@" --json)

%/smooth.ply: %/$(medmesh_decimated).ply
	@echo "medmesh: surfsmooth $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,surfsmooth,$*,"$(medmesh_bin)surfsmooth" "$<" --method $(SMOOTH_METHOD) --iterations $(SMOOTH_ITERATIONS) --lambda $(SMOOTH_LAMBDA) --feature-angle $(FEATURE_ANGLE) $(if $(and $(call medmesh_on,$(MULTI)),$(call medmesh_on,$(MULTI_VOLUMES))),--volumes "$*/vol2surf.json") $(SMOOTH_ARGS) --threads $(THREADS) -o "$@" --json)

# The mesh and the boundary surface it has (mesh.surf.ply: the surface the mesher was given, or
# the one vol2tet made).
ifeq ($(MESHER),surf2tet)
%/mesh.node %/mesh.ele %/mesh.face %/mesh.vtk %/mesh.surf.ply : %/$(medmesh_final).ply
	@echo "medmesh: surf2tet $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,surf2tet,$*,"$(medmesh_bin)surf2tet" "$<" --switches $(TETGEN_SWITCHES) $(if $(call medmesh_on,$(MULTI)),--regions) $(SURF2TET_ARGS) --threads $(THREADS) -o "$*/mesh" --json)
	@ln -f "$<" "$*/mesh.surf.ply" 2>/dev/null || cp -p "$<" "$*/mesh.surf.ply"
else ifeq ($(MESHER),vol2tet)
# vol2tet meshes the tissue's label in the volume when it has one (LABEL_<tissue>), otherwise the
# 0/255 mask volseg made (which vol2tet takes as label 1).
medmesh_vol2tet_input = $(if $(LABEL_$(call medmesh_tissue,$1)),$(call medmesh_volume,$1),$1/seg.vdb)
medmesh_vol2tet_label = $(if $(LABEL_$(call medmesh_tissue,$1)),--label $(LABEL_$(call medmesh_tissue,$1)))

%/mesh.node %/mesh.ele %/mesh.face %/mesh.vtk %/mesh.surf.ply : $$(call medmesh_vol2tet_input,$$*)
	@mkdir -p "$*"
	@echo "medmesh: vol2tet $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,vol2tet,$*,"$(medmesh_bin)vol2tet" "$<" $(call medmesh_vol2tet_label,$*) $(VOL2TET_ARGS) --threads $(THREADS) -o "$*/mesh" --json)
else
$(error medmesh.mk: MESHER is surf2tet or vol2tet, not '$(MESHER)')
endif

%/tetquality.json: %/mesh.ele %/mesh.node
	@echo "medmesh: tetquality $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,tetquality,$*,"$(medmesh_bin)tetquality" "$*/mesh" $(if $(call medmesh_on,$(QUALITY_VTK)),--per-element "$*/quality.vtk") --threads $(THREADS) --json)

# The solver deck, from the mesh and its surface.
ifneq ($(FE_FORMAT),)
ifeq ($(filter $(FE_ORDER),1 2),)
$(error medmesh.mk: FE_ORDER is 1 or 2, not '$(FE_ORDER)')
endif
%/mesh.$(FE_FORMAT): %/mesh.vtk $(if $(filter 2,$(FE_ORDER)),%/$(FE_SURFACE))
	@echo "medmesh: tet2fem $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,tet2fem,$*,"$(medmesh_bin)tet2fem" "$*/mesh.vtk" --order $(FE_ORDER) $(if $(filter 2,$(FE_ORDER)),--surface "$*/$(FE_SURFACE)") $(FE_ARGS) --threads $(THREADS) -o "$@" --json)
endif

# Symmetric Hausdorff distance of the mesh's boundary surface to the marching-cubes surface.
%/hausdorff.json: %/mc.ply %/mesh.surf.ply
	@echo "medmesh: hausdorff $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,hausdorff,$*,"$(medmesh_bin)hausdorff" "$*/mc.ply" "$*/mesh.surf.ply" --samples $(HAUSDORFF_SAMPLES) --threads $(THREADS) --json)

# One report per tissue: every step's JSON, its wall time and peak memory, the parameters, and
# VTK's tet MinAngle (vtkMeshQuality, the thesis' measure) beside the true dihedral angles.
ifneq ($(call medmesh_on,$(MULTI)),)
%/report.json: %/tetquality.json %/mesh.vtk
	@echo "medmesh: per-tissue report $(call medmesh_tissue,$*)" >&2
	@"$(MEDMESH_PYTHON)" "$(medmesh_scripts)/multi_report.py" "$*" "$(call medmesh_volume,$*)" --bin "$(MEDMESH_BIN)" \
	  --names "$(MULTI_NAMES)" $(if $(MULTI_SINGLE),--single "$(MULTI_SINGLE)") --md "$*/table.md" >/dev/null \
	  || { echo "medmesh: error: step report failed for tissue $(call medmesh_tissue,$*)" >&2; exit 1; }
else
%/report.json: %/tetquality.json $(if $(call medmesh_on,$(HAUSDORFF)),%/hausdorff.json) %/mesh.vtk $(if $(FE_FORMAT),%/mesh.$(FE_FORMAT))
	@"$(MEDMESH_PYTHON)" "$(medmesh_scripts)/tissue_report.py" "$*" "$(call medmesh_tissue,$*)" \
	  'MESHER=$(MESHER)' 'DECIMATE=$(DECIMATE)' 'DECIMATE_REDUCTION=$(DECIMATE_REDUCTION)' \
	  'DECIMATE_METHOD=$(DECIMATE_METHOD)' 'SMOOTH=$(SMOOTH)' 'SMOOTH_METHOD=$(SMOOTH_METHOD)' \
	  'SMOOTH_ITERATIONS=$(SMOOTH_ITERATIONS)' 'SMOOTH_LAMBDA=$(SMOOTH_LAMBDA)' 'FEATURE_ANGLE=$(FEATURE_ANGLE)' \
	  'ISLANDS=$(ISLANDS)' 'SHRINK=$(SHRINK)' 'GAUSSIAN=$(GAUSSIAN)' 'TETGEN_SWITCHES=$(TETGEN_SWITCHES)' \
	  'FE_FORMAT=$(FE_FORMAT)' 'FE_ORDER=$(FE_ORDER)' \
	  || { echo "medmesh: error: step report failed for tissue $(call medmesh_tissue,$*)" >&2; exit 1; }
endif

# meshview: the tissue's page (view.html: the scan with the mesh's outline on its slices, the mesh in
# 3-D, a clip plane coloured by quality) and, with PICTURES=on, its picture (view.png: the mesh beside
# the axial slice through it, by headless Chromium: one browser start per tissue). report.html (and
# report.md) beside report.json: the tables, the picture, the dihedral and alpha histograms.
PICTURES ?= on
PICTURE_SIZE ?= 1000x450
%/view.html: %/mesh.ele %/mesh.node $$(call medmesh_volume,$$*)
	@echo "medmesh: meshview $(call medmesh_tissue,$*)" >&2
	@$(call medmesh_run,meshview,$*,"$(medmesh_bin)meshview" "$(call medmesh_volume,$*)" "$*/mesh" --title "$(call medmesh_tissue,$*)" $(if $(call medmesh_on,$(PICTURES)),--view 3d+axial --png "$*/view.png" --size $(PICTURE_SIZE)) -o "$@" --json)

%/report.html: %/report.json %/view.html
	@"$(MEDMESH_PYTHON)" "$(medmesh_scripts)/report_md.py" "$(call medmesh_tissue,$*)" "$*/report.json" >"$*/report.md.tmp" \
	  && mv -f "$*/report.md.tmp" "$*/report.md" \
	  && "$(MEDMESH_PYTHON)" "$(medmesh_scripts)/report_html.py" "$*/report.md" "$@" --tissue "$(call medmesh_tissue,$*)=$*" \
	  || { echo "medmesh: error: step report.html failed for tissue $(call medmesh_tissue,$*)" >&2; rm -f "$*/report.md.tmp"; exit 1; }

.PRECIOUS: %/seg.vdb %/mc.ply %/dec.ply %/smooth.ply %/mesh.node %/mesh.ele %/mesh.face %/mesh.vtk \
  %/mesh.surf.ply %/tetquality.json %/hausdorff.json $(if $(FE_FORMAT),%/mesh.$(FE_FORMAT)) %/view.html
