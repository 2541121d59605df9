# SPDX-License-Identifier: MIT
# tests/kernel/kernel.mk - `make test-kernel`: qshade's Linux backends on Debian's own kernel,
# booted under QEMU (TCG), against gpio-sim and a recording virtual SPI controller.
# Included by the top-level Makefile; see docs/kernel-tests.md.
#
#   make test-kernel                  everything (downloads cached in build/kernel/)
#   make test-kernel KT_CASES="10-raw 30-panel"  only those cases (tests/kernel/cases/*.sh)
#   make test-kernel KT_REFRESH=1     forget the cached kernel, download the current one
#   make test-kernel KT_CASES=63-can-soak KT_SOAK_FRAMES=1000 KT_CASE_TIMEOUT=3600 KT_TIMEOUT=3700
#   (KT_SOAK_RUNS=auth-10000: only the authenticated run)
#                                     the CAN fault soak's long run
#
# Hooks for later test suites (e.g. CAN): add tests/kernel/progs/NAME.c (built statically
# against the firmware, hal/linux, hal/sim and sim sources, installed as /bin/NAME in the
# guest) and tests/kernel/cases/NN-name.sh (run by the guest's /init in name order); put
# other static binaries in KT_EXTRA_BINS and Debian modules in KT_MODULES.

KT_DIR := $(B)/kernel
KT_PROG_SRC := $(sort $(wildcard tests/kernel/progs/*.c))
KT_PROGS := $(patsubst tests/kernel/progs/%.c,$(KT_DIR)/progs/%,$(KT_PROG_SRC))
# the CAN tools themselves, static, for the node/client cases (cases/6x-can-*.sh)
KT_QS_TOOLS := $(KT_DIR)/progs/qshade-node $(KT_DIR)/progs/qshade-can
KT_PROGS += $(KT_QS_TOOLS)
KT_EXTRA_BINS ?=
KT_MODULES ?= configfs can-dev can can-raw can-isotp vcan
KT_CASES ?=
KT_TIMEOUT ?= 360
KT_CASE_TIMEOUT ?= 150
KT_SOAK_FRAMES ?= 30
KT_SOAK_RUNS ?=

# The guest programs are static, built without sanitizers (they run under TCG).
KT_HAL_SRC := $(sort $(wildcard hal/linux/*.c hal/sim/*.c))
KT_SIM_SRC := $(filter-out sim/tools/%,$(SIM_SRC))
# static: libpng and zlib have static archives in Debian, assimp has none (no model import in
# the guest: the cases send scripts and .qsm blobs)
KT_CFLAGS := -std=c11 -O2 -g $(WARN) -Wno-missing-prototypes $(FW_INC) \
             -Ihal/linux -Ihal/sim -Isim -Itests/kernel/progs -DQSIM_WITH_PNG=1 -DQSIM_WITH_ASSIMP=0
KT_LDLIBS := -lgpiod -lpng16 -lz -lm
KT_OBJ := $(KT_DIR)/obj
KT_LIBS := $(KT_DIR)/libkt_hal.a $(KT_DIR)/libkt_sim.a $(KT_DIR)/libkt_fw.a

$(KT_OBJ)/%.o: %.c $(FW_HDR) $(SIM_HDR) $(wildcard hal/*/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(KT_CFLAGS) -c $< -o $@
$(KT_DIR)/libkt_fw.a: $(patsubst %.c,$(KT_OBJ)/%.o,$(FW_SRC))
	@rm -f $@; ar rcs $@ $^
$(KT_DIR)/libkt_hal.a: $(patsubst %.c,$(KT_OBJ)/%.o,$(KT_HAL_SRC))
	@rm -f $@; ar rcs $@ $^
$(KT_DIR)/libkt_sim.a: $(patsubst %.c,$(KT_OBJ)/%.o,$(KT_SIM_SRC))
	@rm -f $@; ar rcs $@ $^
# A program that includes a qshade header links the project's libraries; the others (raw
# checks of the VM itself) only libc and libgpiod, so they build whatever state the project is in.
KT_QS_PROG_SRC := $(if $(KT_PROG_SRC),$(shell grep -l '^\#include "qshade' $(KT_PROG_SRC)))
KT_GROUP := -Wl,--start-group $(KT_LIBS) -Wl,--end-group
KT_QS_PROGS := $(patsubst tests/kernel/progs/%.c,$(KT_DIR)/progs/%,$(KT_QS_PROG_SRC))
$(KT_QS_PROGS): $(KT_LIBS)
$(KT_QS_TOOLS): $(KT_DIR)/progs/qshade-%: sim/tools/qshade_%.c $(KT_LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(KT_CFLAGS) -static -o $@ $< $(KT_GROUP) $(KT_LDLIBS)
$(KT_DIR)/progs/%: tests/kernel/progs/%.c $(wildcard tests/kernel/progs/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(KT_CFLAGS) -static -o $@ $< $(if $(filter $@,$(KT_QS_PROGS)),$(KT_GROUP)) $(KT_LDLIBS)

.PHONY: test-kernel kernel-progs
kernel-progs: $(KT_PROGS)

# run.sh host/prepare exit 77 when the tests cannot run here (not root and packages missing,
# or no network and nothing cached): they have printed "kernel tests skipped: <why>", and make
# goes on. The guest programs build while the kernel downloads.
# One run at a time per build tree (make test in two shells would share build/kernel/).
.PHONY: test-kernel-locked
test-kernel:
	@mkdir -p $(KT_DIR); flock $(KT_DIR)/.lock $(MAKE) --no-print-directory test-kernel-locked
test-kernel-locked:
	@t0=$$(date +%s); rc=0; export KT_DIR=$(KT_DIR); bash tests/kernel/run.sh host || rc=$$?; \
	if [ $$rc = 77 ]; then exit 0; elif [ $$rc != 0 ]; then exit $$rc; fi; \
	( $(MAKE) --no-print-directory -k -j$(JOBS) kernel-progs >$(KT_DIR)/progs.log 2>&1; echo $$? >$(KT_DIR)/progs.rc ) & \
	pp=$$!; bash tests/kernel/run.sh prepare || rc=$$?; wait $$pp; \
	if [ $$rc = 77 ]; then exit 0; elif [ $$rc != 0 ]; then exit $$rc; fi; \
	if [ "$$(cat $(KT_DIR)/progs.rc)" != 0 ]; then grep -E 'error|Error' $(KT_DIR)/progs.log | head -20; \
	  echo "kernel: some guest test programs did not build (log: $(KT_DIR)/progs.log); each counts as a failure"; fi; \
	echo "kernel: host side ready after $$(( $$(date +%s) - t0 )) s"; \
	KT_DIR=$(KT_DIR) KT_PROGS="$(KT_PROGS)" KT_EXTRA_BINS="$(KT_EXTRA_BINS)" KT_MODULES="$(KT_MODULES)" \
	  KT_CASES="$(KT_CASES)" KT_TIMEOUT=$(KT_TIMEOUT) KT_CASE_TIMEOUT=$(KT_CASE_TIMEOUT) KT_SOAK_FRAMES=$(KT_SOAK_FRAMES) KT_SOAK_RUNS="$(KT_SOAK_RUNS)" bash tests/kernel/run.sh boot; rc=$$?; \
	echo "kernel: wall time $$(( $$(date +%s) - t0 )) s"; exit $$rc
