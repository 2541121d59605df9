# SPDX-License-Identifier: MIT
# tests/arm64/arm64.mk - aarch64 Linux (Raspberry-Pi-class boards driving SPI panels), cross-built
# and run under qemu-user; included by the top-level Makefile (docs/firmware-targets.md,
# "aarch64 Linux (qemu-user)").
#
#   make arm64        cross-build into build/arm64/: libqshade.a (freestanding flags), the Linux
#                     HAL libqshade_linux.a (spidev, SocketCAN, CAN_ISOTP, time: every backend but
#                     libgpiod's), libqshade_host.a and libqshade_sim.a (no libpng, no assimp),
#                     qshade-fwt-host, qshade-fwt-host-small, qshade-fwt-host-portable
#                     (QS_CFG_SHADE_SIMD 0: no NEON head), simd-exact and qshade-panel
#   make count-arm64  instructions per covered px of sphere-bench (gouraud-incr) under qemu-aarch64
#                     with the count plugin, NEON heads vs QS_CFG_SHADE_SIMD 0 (tests/arm64/count.sh):
#                     build/arm64/count/count-table.md
#   make test-arm64   runs them under qemu-aarch64 and compares with the x86 build (part of `make
#                     test`; skipped, saying why, without the cross compiler or qemu-aarch64):
#                     tests/arm64/run.sh, then tests/arm64/plant_test.sh (planted faults it catches)
#
# Debian packages (in the Makefile's DEB_PKGS): gcc-aarch64-linux-gnu, libc6-dev-arm64-cross,
# qemu-user. Debian has no arm64 cross package of libgpiod, libpng or assimp: the cross build is
# WITH_PNG=0 WITH_ASSIMP=0 (PPM output, procedural meshes and .qsm blobs), and qshade-panel links
# tests/arm64/gpio_none.c in place of hal/linux/gpio_gpiod.c (GPIO open fails and says so);
# gpio_gpiod.c is compiled for aarch64 against the host's libgpiod 1.6 header (the header has no
# architecture-dependent part), not linked. Uses the Makefile's B, FW_SRC, FW_HDR, FW_INC, WARN,
# LINUX_SRC, HOST_SRC, SIM_SRC, SIM_HDR and firmware.mk's FWT, FWT_DIR, FWT_HDRS, FWT_IMG_INC.

A64 := $(B)/arm64
A64_TC ?= aarch64-linux-gnu-
A64_CC := $(A64_TC)gcc
A64_QEMU ?= qemu-aarch64
A64_SYSROOT ?= /usr/aarch64-linux-gnu
# the firmware as a board's build would take it (README, "Plain files"), warnings are errors
A64_FW_CFLAGS := -std=c11 -O2 -g -ffreestanding -Werror $(WARN) $(FW_INC)
A64_CFLAGS := -std=c11 -O2 -g -Werror $(WARN) $(FW_INC) -Isim -Ihal/sim -Ihal/linux \
              -DQSIM_WITH_PNG=0 -DQSIM_WITH_ASSIMP=0
A64_LINUX_SRC := $(filter-out hal/linux/gpio_gpiod.c,$(LINUX_SRC))
A64_FWT_SRC := $(FWT_DIR)/host_main.c $(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c

# objects: firmware (freestanding), firmware with the smallest span loops, everything else
$(A64)/fw/%.o: %.c $(FW_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_FW_CFLAGS) -c $< -o $@
$(A64)/fw-small/%.o: %.c $(FW_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_FW_CFLAGS) -DQS_CFG_SHADE_FUSED_LOOPS=0 -c $< -o $@
$(A64)/fw-portable/%.o: %.c $(FW_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_FW_CFLAGS) -DQS_CFG_SHADE_SIMD=0 -c $< -o $@
$(A64)/obj/%.o: %.c $(FW_HDR) $(SIM_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_CFLAGS) -c $< -o $@
$(A64)/obj/$(FWT_DIR)/%.o: $(FWT_DIR)/%.c $(FWT_HDRS) $(SIM_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_CFLAGS) $(FWT_IMG_INC) -c $< -o $@

$(A64)/libqshade.a: $(patsubst %.c,$(A64)/fw/%.o,$(FW_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^
$(A64)/libqshade-small.a: $(patsubst %.c,$(A64)/fw-small/%.o,$(FW_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^
$(A64)/libqshade-portable.a: $(patsubst %.c,$(A64)/fw-portable/%.o,$(FW_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^
$(A64)/libqshade_linux.a: $(patsubst %.c,$(A64)/obj/%.o,$(A64_LINUX_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^
$(A64)/libqshade_host.a: $(patsubst %.c,$(A64)/obj/%.o,$(HOST_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^
$(A64)/libqshade_sim.a: $(patsubst %.c,$(A64)/obj/%.o,$(SIM_SRC))
	@rm -f $@; $(A64_TC)ar rcs $@ $^

# hal/linux/gpio_gpiod.c compiled (not linked) against the host's <gpiod.h>
$(A64)/gpio_gpiod.o: hal/linux/gpio_gpiod.c $(FW_HDR) hal/linux/qshade_linux.h
	@mkdir -p $(A64)/gpiod-include
	@ln -sf /usr/include/gpiod.h $(A64)/gpiod-include/gpiod.h
	$(A64_CC) $(A64_CFLAGS) -idirafter $(A64)/gpiod-include -c $< -o $@

# the firmware test set's host program (firmware.mk's qshade-fwt-host, without libpng and assimp,
# which it does not use), and the same with QS_CFG_SHADE_FUSED_LOOPS 0
$(A64)/qshade-fwt-host: $(patsubst %.c,$(A64)/obj/%.o,$(A64_FWT_SRC)) $(A64)/libqshade_sim.a $(A64)/libqshade.a
	$(A64_CC) -o $@ $^ -lm
$(A64)/qshade-fwt-host-small: $(patsubst %.c,$(A64)/obj/%.o,$(A64_FWT_SRC)) $(A64)/libqshade_sim.a $(A64)/libqshade-small.a
	$(A64_CC) -o $@ $^ -lm
# the same with QS_CFG_SHADE_SIMD 0 (no NEON head: the portable loops of every other target)
$(A64)/qshade-fwt-host-portable: $(patsubst %.c,$(A64)/obj/%.o,$(A64_FWT_SRC)) $(A64)/libqshade_sim.a $(A64)/libqshade-portable.a
	$(A64_CC) -o $@ $^ -lm
# the NEON head against the portable loop, span by span (tests/arm64/simd_exact.c)
$(A64)/simd-exact: tests/arm64/simd_exact.c tests/firmware/simd_exact.h $(FW_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_CFLAGS) -Ifirmware/src/shade/kernel -Itests/firmware -o $@ $<
# the count program (count_a64.c), with the NEON heads and with QS_CFG_SHADE_SIMD 0; not PIE, so
# the plugin's addresses are nm's
$(A64)/count-neon: $(A64)/obj/tests/arm64/count_a64.o $(patsubst %.c,$(A64)/obj/%.o,$(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c) \
                   $(A64)/libqshade_sim.a $(A64)/libqshade.a
	$(A64_CC) -no-pie -o $@ $^ -lm
$(A64)/count-portable: $(A64)/obj/tests/arm64/count_a64.o $(patsubst %.c,$(A64)/obj/%.o,$(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c) \
                       $(A64)/libqshade_sim.a $(A64)/libqshade-portable.a
	$(A64_CC) -no-pie -o $@ $^ -lm
$(A64)/obj/tests/arm64/count_a64.o: tests/arm64/count_a64.c $(FWT_HDRS) $(SIM_HDR)
	@mkdir -p $(dir $@)
	$(A64_CC) $(A64_CFLAGS) $(FWT_IMG_INC) -c $< -o $@
# qshade-panel as `make panel-tools WITH_PNG=0 WITH_ASSIMP=0` links it, GPIO from gpio_none.c
$(A64)/qshade-panel: $(A64)/obj/sim/tools/qshade_panel.o $(A64)/libqshade_host.a $(A64)/obj/tests/arm64/gpio_none.o \
                     $(A64)/libqshade_linux.a $(A64)/libqshade.a
	$(A64_CC) -o $@ $^ -lm

A64_ALL := $(A64)/libqshade.a $(A64)/libqshade_linux.a $(A64)/gpio_gpiod.o $(A64)/qshade-fwt-host \
           $(A64)/qshade-fwt-host-small $(A64)/qshade-fwt-host-portable $(A64)/simd-exact $(A64)/qshade-panel
.PHONY: arm64 test-arm64 count-arm64
count-arm64: $(A64)/count-neon $(A64)/count-portable $(FWT)/qshade-count.so
	@A64_RUNNER="$(A64_QEMU) -L $(A64_SYSROOT)" A64_NM=$(A64_TC)nm bash tests/arm64/count.sh $(A64)/count \
	  $(FWT)/qshade-count.so $(A64)/count-neon $(A64)/count-portable
arm64: $(A64_ALL)
	@true
A64_HAVE = command -v $(A64_CC) >/dev/null 2>&1 && command -v $(A64_QEMU) >/dev/null 2>&1 && \
           [ -e $(A64_SYSROOT)/lib/ld-linux-aarch64.so.1 ]
test-arm64:
	@if ! $(A64_HAVE); then \
	  echo "test-arm64: skipped: needs $(A64_CC), $(A64_QEMU) and $(A64_SYSROOT) (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user)"; \
	  exit 0; fi; \
	t0=$$(date +%s); mkdir -p $(A64); \
	$(MAKE) --no-print-directory -j$(JOBS) $(A64_ALL) $(FWT)/qshade-fwt-host $(B)/qshade-panel $(B)/qshade-mesh >$(A64)/build.log 2>&1 \
	  || { tail -30 $(A64)/build.log; echo "test-arm64: build FAILED (log: $(A64)/build.log)"; exit 1; }; \
	echo "test-arm64: built in $$(( $$(date +%s) - t0 )) s"; \
	export A64_RUNNER="$(A64_QEMU) -L $(A64_SYSROOT)" A64_NM=$(A64_TC)nm A64_AR=$(A64_TC)ar A64_CC=$(A64_CC); \
	bash tests/arm64/run.sh $(A64) $(FWT)/qshade-fwt-host $(B)/qshade-panel $(B)/qshade-mesh && \
	  bash tests/arm64/plant_test.sh $(A64) $(FWT)/qshade-fwt-host $(B)/qshade-panel $(B)/qshade-mesh
