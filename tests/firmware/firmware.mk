# SPDX-License-Identifier: MIT
# tests/firmware/firmware.mk - firmware on real targets, included by the Makefile.
#
#   make firmware       library (-O2, every method and format) + test, count and fault images
#                       for every target, the board images, the host program, the count plugin,
#                       hal/mcu (Cortex-M HAL backends) and its test image per ARM target
#   make firmware-test  runs the test images under QEMU and compares their checksums with the
#                       host program's (part of `make test`); checks every image's symbols
#   make size           flash / RAM per target and per profile (-Os): build/fw/size-table.md
#   make count-arm      exact instruction counts (QEMU plugin) on Cortex-M4 and M0+:
#                       build/fw/count/count-table.md (FWT_COUNT_TARGETS to choose, any of
#                       FWT_CPUS: FWT_COUNT_TARGETS="m4 m33 m55")
#
# Targets: m0plus (Cortex-M0+: run on mps2-an385, an ARMv6-M binary on the M3 model, and,
# as m0plus-mb, the 16 KB set on QEMU's micro:bit, a Cortex-M0 = ARMv6-M core), m3
# (mps2-an385), m4 (mps2-an386), m7 (mps2-an500), m33 (Cortex-M33, Armv8-M mainline + DSP:
# mps2-an505, Secure state, linker/cortex-m/mps2-an505.ld), m55 (Cortex-M55, Armv8.1-M, soft
# float, MVE off: mps3-an547, ITCM + DTCM, mps3-an547.ld), m55mve (the M55 with integer MVE:
# library, test image, the Helium head's simd-exact image, count images with and without the
# head: m55mve, m55mve-nosimd), rv32 (virt), stm32f411 (Cortex-M4 board memory map: the test
# image is linked, not run; the panel image's run build, panel-run.elf, runs on QEMU's
# netduinoplus2, an STM32F405 with the same SPI1 block modelled, and qshade-mmio.so counts its
# stores to SPI1 DR). HAL images on mps2-an385/an386/an500/an505. Outputs under build/fw/. Uses
# the Makefile's B, FW_SRC, FW_HDR, FW_INC, WARN, CC, HOST_CFLAGS, SIM_CFLAGS_EXTRA, SIM_LIBS.

FWT := $(B)/fw
FWT_DIR := tests/firmware
FWT_CPUS := m0plus m3 m4 m7 m33 m55 rv32
FWT_COUNT_TARGETS ?= m4 m0plus

FWT_m0plus_TC := arm-none-eabi-
FWT_m0plus_ARCH := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
FWT_m3_TC := arm-none-eabi-
FWT_m3_ARCH := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
FWT_m4_TC := arm-none-eabi-
FWT_m4_ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=soft
FWT_m7_TC := arm-none-eabi-
FWT_m7_ARCH := -mcpu=cortex-m7 -mthumb -mfloat-abi=soft
# Armv8-M: the M33 with its DSP extension (as the M4: __ARM_FEATURE_DSP, SIMD32), the M55 as an
# integer build: with -mfloat-abi=soft gcc 12 leaves MVE off (__ARM_FEATURE_MVE undefined, also
# for +mve); MVE needs the FP register file (softfp or hard ABI), docs/firmware-targets.md
FWT_m33_TC := arm-none-eabi-
FWT_m33_ARCH := -mcpu=cortex-m33 -mthumb -mfloat-abi=soft
FWT_m55_TC := arm-none-eabi-
FWT_m55_ARCH := -mcpu=cortex-m55 -mthumb -mfloat-abi=soft
# m55mve: the M55 with integer MVE (__ARM_FEATURE_MVE 1, no FP: __ARM_FP undefined); library,
# test, simd-exact and count images (no size or fault image): the startup enables CP10/CP11 for it (`=`:
# the FWT_ARM_* values are set below)
FWT_m55mve_TC := arm-none-eabi-
FWT_m55mve_ARCH := -mcpu=cortex-m55+nofp -mthumb -mfloat-abi=softfp
FWT_m55mve_START = $(FWT_ARM_START)
FWT_m55mve_LIBGCC = $(FWT_ARM_LIBGCC)
FWT_m55mve_LDDIR = $(FWT_ARM_LDDIR)
FWT_m55mve_LD := linker/cortex-m/mps3-an547.ld
FWT_rv32_TC := riscv64-unknown-elf-
FWT_rv32_ARCH := -march=rv32imac_zicsr -mabi=ilp32 -mcmodel=medany

# link: ARM picks its libgcc multilib from the flags; the riscv multilib list has no
# rv32imac_zicsr, so take rv32imac/ilp32's libgcc by name (at recipe time: after `make deps`)
FWT_ARM_START := linker/cortex-m/startup.c
FWT_ARM_LIBGCC := -lgcc
FWT_RV_START := linker/riscv/start.S linker/riscv/trap.c
FWT_RV_LIBGCC := `riscv64-unknown-elf-gcc -march=rv32imac -mabi=ilp32 -print-libgcc-file-name`
FWT_m0plus_START := $(FWT_ARM_START)
FWT_m3_START := $(FWT_ARM_START)
FWT_m4_START := $(FWT_ARM_START)
FWT_m7_START := $(FWT_ARM_START)
FWT_m33_START := $(FWT_ARM_START)
FWT_m55_START := $(FWT_ARM_START)
FWT_rv32_START := $(FWT_RV_START)
FWT_m0plus_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_m3_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_m4_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_m7_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_m33_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_m55_LIBGCC := $(FWT_ARM_LIBGCC)
FWT_rv32_LIBGCC := $(FWT_RV_LIBGCC)
FWT_ARM_LD := linker/cortex-m/generic.ld
# the directory the memory maps INCLUDE their shared sections from (by bare name)
FWT_ARM_LDDIR := -Llinker/cortex-m
FWT_m0plus_LDDIR := $(FWT_ARM_LDDIR)
FWT_m3_LDDIR := $(FWT_ARM_LDDIR)
FWT_m4_LDDIR := $(FWT_ARM_LDDIR)
FWT_m7_LDDIR := $(FWT_ARM_LDDIR)
FWT_m33_LDDIR := $(FWT_ARM_LDDIR)
FWT_m55_LDDIR := $(FWT_ARM_LDDIR)
FWT_rv32_LDDIR := -Llinker/riscv
FWT_m0plus_LD := $(FWT_ARM_LD)
FWT_m3_LD := $(FWT_ARM_LD)
FWT_m4_LD := $(FWT_ARM_LD)
FWT_m7_LD := $(FWT_ARM_LD)
FWT_m33_LD := linker/cortex-m/mps2-an505.ld
FWT_m55_LD := linker/cortex-m/mps3-an547.ld
FWT_rv32_LD := linker/riscv/virt.ld

FWT_PROF_all :=
FWT_PROF_gouraud := -DQS_CONFIG_FILE='"profiles/gouraud_only.h"'
FWT_PROF_phong := -DQS_CONFIG_FILE='"profiles/phong.h"'
FWT_PROFILES := all gouraud phong

FWT_CFLAGS := -std=c11 -g -ffreestanding -nostdlib -ffunction-sections -fdata-sections $(WARN) $(FW_INC)
FWT_LDFLAGS := -nostdlib -Wl,--gc-sections
FWT_IMG_INC := -I$(FWT)/gen -I$(FWT_DIR)
FWT_COMMON_SRC := $(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c $(FWT_DIR)/semihost.c $(FWT_DIR)/libc_support.c
FWT_HDRS := $(FW_HDR) $(wildcard $(FWT_DIR)/*.h) $(FWT)/gen/sphere_bench_mesh.h $(FWT)/gen/sphere_bench_convex_mesh.h $(wildcard hal/mcu/*.h)
# hal/mcu (Cortex-M backends): a library per ARM target (checked like the firmware's), the HAL
# image run on the mps2 boards, the STM32F411 panel image (board build; its run build runs on
# netduinoplus2)
FWT_HAL_SRC := $(sort $(wildcard hal/mcu/*.c))
FWT_HAL_CPUS := m0plus m3 m4 m7 m33
FWT_HAL_LIB_CPUS := $(FWT_HAL_CPUS) m55
# the M33's HAL image: mps2-an505's addresses and clock (image_hal.c); the M55's board (mps3-an547)
# has no PL022 behind its display (docs/firmware-targets.md), so only its library is built
FWT_HAL_DEF_m33 := -DFWT_HAL_AN505
FWT_HAL_INC := -Ihal/mcu
FWT_LDS := $(wildcard linker/*/*.ld)
FWT_LIB_HDR := $(FW_HDR) $(wildcard firmware/config/profiles/*.h)

# ---- libraries: $(FWT)/CPU/lib-PROFILE-OPT/libqshade.a -------------------------------------
# $(1) cpu, $(2) profile, $(3) optimization (-O2, -Os)
define FWT_LIB
$(FWT)/$(1)/lib-$(2)$(3)/%.o: %.c $(FWT_LIB_HDR)
	@mkdir -p $$(dir $$@)
	$(FWT_$(1)_TC)gcc $(FWT_$(1)_ARCH) $(3) $(FWT_CFLAGS) $(FWT_PROF_$(2)) -c $$< -o $$@
$(FWT)/$(1)/lib-$(2)$(3)/libqshade.a: $(patsubst %.c,$(FWT)/$(1)/lib-$(2)$(3)/%.o,$(FW_SRC))
	@rm -f $$@; $(FWT_$(1)_TC)ar rcs $$@ $$^
endef
$(foreach c,$(FWT_CPUS),$(foreach p,$(FWT_PROFILES),$(eval $(call FWT_LIB,$(c),$(p),-O2))$(eval $(call FWT_LIB,$(c),$(p),-Os))))
$(eval $(call FWT_LIB,m55mve,all,-O2))
# m55mve-nosimd: the same flags with the portable loops only (QS_CFG_SHADE_SIMD=0), the Helium
# head's baseline for count-arm (FWT_COUNT_TARGETS="m55mve m55mve-nosimd")
FWT_m55mve-nosimd_TC := $(FWT_m55mve_TC)
FWT_m55mve-nosimd_ARCH := $(FWT_m55mve_ARCH) -DQS_CFG_SHADE_SIMD=0
FWT_m55mve-nosimd_START = $(FWT_ARM_START)
FWT_m55mve-nosimd_LIBGCC = $(FWT_ARM_LIBGCC)
FWT_m55mve-nosimd_LDDIR = $(FWT_ARM_LDDIR)
FWT_m55mve-nosimd_LD := $(FWT_m55mve_LD)
$(eval $(call FWT_LIB,m55mve-nosimd,all,-O2))

# ---- images --------------------------------------------------------------------------------
# $(1) image path, $(2) cpu, $(3) link script, $(4) sources, $(5) extra flags, $(6) library
define FWT_IMAGE
$(1): $(4) $(FWT_$(2)_START) $(6) $(FWT_HDRS) $(FWT_LDS)
	@mkdir -p $$(dir $$@)
	$(FWT_$(2)_TC)gcc $(FWT_$(2)_ARCH) -O2 $(FWT_CFLAGS) $(FWT_IMG_INC) $(5) $(FWT_LDFLAGS) \
	  $(FWT_$(2)_LDDIR) -T $(3) -Wl,-Map=$$@.map -o $$@ $(FWT_$(2)_START) $(4) $(6) $(FWT_$(2)_LIBGCC)
endef
FWT_LIB_O2 = $(FWT)/$(1)/lib-all-O2/libqshade.a
# test images: every cpu with the generic map; the micro:bit set; the board image
$(foreach c,$(FWT_CPUS) m55mve,$(eval $(call FWT_IMAGE,$(FWT)/$(c)/test.elf,$(c),$(FWT_$(c)_LD),$(FWT_COMMON_SRC) $(FWT_DIR)/image_test.c,,$(call FWT_LIB_O2,$(c)))))
$(eval $(call FWT_IMAGE,$(FWT)/m0plus/test-microbit.elf,m0plus,linker/cortex-m/microbit.ld,$(FWT_COMMON_SRC) $(FWT_DIR)/image_test.c,-DFWT_NO_SPHERE_BENCH -DFWT_IMAGE_FLAGS=FWT_SET_SMALL,$(call FWT_LIB_O2,m0plus)))
$(eval $(call FWT_IMAGE,$(FWT)/stm32f411/test.elf,m4,linker/cortex-m/stm32f411.ld,$(FWT_COMMON_SRC) $(FWT_DIR)/image_test.c,,$(call FWT_LIB_O2,m4)))
# the Helium head's span-level exactness image (m55mve; the library's internal span_simd.h)
$(eval $(call FWT_IMAGE,$(FWT)/m55mve/simd-exact.elf,m55mve,$(FWT_m55mve_LD),$(FWT_COMMON_SRC) $(FWT_DIR)/image_simd_exact.c,-Ifirmware/src/shade/kernel,$(call FWT_LIB_O2,m55mve)))
# count images and fault images
$(foreach c,$(FWT_CPUS) m55mve m55mve-nosimd,$(eval $(call FWT_IMAGE,$(FWT)/$(c)/count.elf,$(c),$(FWT_$(c)_LD),$(FWT_COMMON_SRC) $(FWT_DIR)/image_count.c,,$(call FWT_LIB_O2,$(c)))))
FWT_FAULT_LD_m0plus := linker/cortex-m/microbit.ld
FWT_FAULT_CPUS := m0plus m3 m33 m55 rv32
$(foreach c,$(FWT_FAULT_CPUS),$(eval $(call FWT_IMAGE,$(FWT)/$(c)/fault.elf,$(c),$(or $(FWT_FAULT_LD_$(c)),$(FWT_$(c)_LD)),$(FWT_COMMON_SRC) $(FWT_DIR)/image_fault.c,-DFWT_NO_SPHERE_BENCH,$(call FWT_LIB_O2,$(c)))))

# hal/mcu: $(FWT)/CPU/hal/libqshade_mcu.a, $(FWT)/CPU/hal.elf, $(FWT)/stm32f411/panel.elf
define FWT_HAL_LIB
$(FWT)/$(1)/hal/%.o: %.c $(FW_HDR) $(wildcard hal/mcu/*.h)
	@mkdir -p $$(dir $$@)
	$(FWT_$(1)_TC)gcc $(FWT_$(1)_ARCH) -O2 $(FWT_CFLAGS) $(FWT_HAL_INC) -c $$< -o $$@
$(FWT)/$(1)/hal/libqshade_mcu.a: $(patsubst %.c,$(FWT)/$(1)/hal/%.o,$(FWT_HAL_SRC))
	@rm -f $$@; $(FWT_$(1)_TC)ar rcs $$@ $$^
endef
$(foreach c,$(FWT_HAL_LIB_CPUS),$(eval $(call FWT_HAL_LIB,$(c))))
$(foreach c,$(FWT_HAL_CPUS),$(eval $(call FWT_IMAGE,$(FWT)/$(c)/hal.elf,$(c),$(FWT_$(c)_LD),$(FWT_COMMON_SRC) $(FWT_DIR)/image_hal.c,-DFWT_NO_SPHERE_BENCH $(FWT_HAL_DEF_$(c)) $(FWT_HAL_INC),$(FWT)/$(c)/hal/libqshade_mcu.a $(call FWT_LIB_O2,$(c)))))
$(eval $(call FWT_IMAGE,$(FWT)/stm32f411/panel.elf,m4,linker/cortex-m/stm32f411.ld,$(FWT_DIR)/image_panel_stm32.c $(FWT_DIR)/libc_support.c,$(FWT_HAL_INC),$(FWT)/m4/hal/libqshade_mcu.a $(call FWT_LIB_O2,m4)))
# the same image with its self-checks, run on QEMU's netduinoplus2 (STM32F405: the F411's SPI1 modelled)
$(eval $(call FWT_IMAGE,$(FWT)/stm32f411/panel-run.elf,m4,linker/cortex-m/stm32f411.ld,$(FWT_COMMON_SRC) $(FWT_DIR)/image_panel_stm32.c,-DFWT_NO_SPHERE_BENCH -DFWT_PANEL_RUN $(FWT_HAL_INC),$(FWT)/m4/hal/libqshade_mcu.a $(call FWT_LIB_O2,m4)))

# size images (-Os): $(FWT)/CPU/size-PROFILE-{3d,2d}.elf
define FWT_SIZE_IMAGE
# (libc_support.c: only linked where the library calls memcpy/memset, see check_images.sh)
$(FWT)/$(1)/size-$(2)-$(3).elf: $(FWT_DIR)/image_size.c $(FWT_DIR)/libc_support.c $(FWT_$(1)_START) $(FWT)/$(1)/lib-$(2)-Os/libqshade.a $(FW_HDR) $(FWT_LDS)
	@mkdir -p $$(dir $$@)
	$(FWT_$(1)_TC)gcc $(FWT_$(1)_ARCH) -Os $(FWT_CFLAGS) $(FWT_PROF_$(2)) $(if $(filter 2d,$(3)),-DSIZE_2D) \
	  $(FWT_LDFLAGS) $(FWT_$(1)_LDDIR) -T $(FWT_$(1)_LD) -Wl,-Map=$$@.map -o $$@ $(FWT_$(1)_START) $(FWT_DIR)/image_size.c \
	  $(FWT_DIR)/libc_support.c $(FWT)/$(1)/lib-$(2)-Os/libqshade.a $(FWT_$(1)_LIBGCC)
endef
$(foreach c,$(FWT_CPUS),$(foreach p,$(FWT_PROFILES),$(foreach k,3d 2d,$(eval $(call FWT_SIZE_IMAGE,$(c),$(p),$(k))))))

# ---- host side -------------------------------------------------------------------------------
$(FWT)/gen/sphere_bench_mesh.h: $(B)/qshade-mesh
	@mkdir -p $(dir $@)
	$(B)/qshade-mesh sphere:32:32:rgb --symbol fwt_sphere_bench -o $@ >/dev/null
$(FWT)/gen/sphere_bench_convex_mesh.h: $(B)/qshade-mesh
	@mkdir -p $(dir $@)
	$(B)/qshade-mesh csphere:32:32:rgb --symbol fwt_sphere_bench_convex -o $@ >/dev/null
$(FWT)/qshade-fwt-host: $(FWT_DIR)/host_main.c $(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c $(FWT_HDRS) $(B)/libqshade_sim.a $(B)/libqshade.a
	@mkdir -p $(dir $@)
	$(CC) $(HOST_CFLAGS) $(SIM_CFLAGS_EXTRA) $(FWT_IMG_INC) -o $@ $(FWT_DIR)/host_main.c $(FWT_DIR)/fwt.c \
	  $(FWT_DIR)/sb_mesh.c $(B)/libqshade_sim.a $(B)/libqshade.a $(SIM_LIBS)
# the same host program with the smallest span loops (QS_CFG_SHADE_FUSED_LOOPS 0: format and
# depth test chosen per pixel): its checksums must equal the default build's
$(FWT)/qshade-fwt-host-small: $(FWT_DIR)/host_main.c $(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c $(FWT_HDRS) $(FW_SRC) $(B)/libqshade_sim.a
	@mkdir -p $(dir $@)
	$(CC) $(HOST_CFLAGS) -DQS_CFG_SHADE_FUSED_LOOPS=0 $(SIM_CFLAGS_EXTRA) $(FWT_IMG_INC) -o $@ $(FWT_DIR)/host_main.c \
	  $(FWT_DIR)/fwt.c $(FWT_DIR)/sb_mesh.c $(FW_SRC) $(B)/libqshade_sim.a $(SIM_LIBS)
$(FWT)/qshade-count.so: $(FWT_DIR)/count_plugin.c
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -O2 -Wall -Wextra -fPIC -shared -o $@ $<
$(FWT)/qshade-mmio.so: $(FWT_DIR)/mmio_plugin.c
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -O2 -Wall -Wextra -fPIC -shared -o $@ $<

FWT_TEST_IMAGES := $(foreach c,$(FWT_CPUS) m55mve,$(FWT)/$(c)/test.elf) $(FWT)/m55mve/simd-exact.elf $(FWT)/m0plus/test-microbit.elf \
                   $(FWT)/stm32f411/test.elf $(foreach c,$(FWT_HAL_CPUS),$(FWT)/$(c)/hal.elf) \
                   $(FWT)/stm32f411/panel.elf $(FWT)/stm32f411/panel-run.elf
FWT_HAL_LIBS := $(foreach c,$(FWT_HAL_LIB_CPUS),$(FWT)/$(c)/hal/libqshade_mcu.a)
FWT_COUNT_IMAGES := $(foreach c,$(FWT_CPUS),$(FWT)/$(c)/count.elf)
FWT_FAULT_IMAGES := $(foreach c,$(FWT_FAULT_CPUS),$(FWT)/$(c)/fault.elf)
FWT_SIZE_IMAGES := $(foreach c,$(FWT_CPUS),$(foreach p,$(FWT_PROFILES),$(foreach k,3d 2d,$(FWT)/$(c)/size-$(p)-$(k).elf)))

.PHONY: firmware firmware-test size count-arm fwt-images fwt-size-images
fwt-images: $(FWT_TEST_IMAGES) $(FWT_COUNT_IMAGES) $(FWT_FAULT_IMAGES) $(FWT)/qshade-fwt-host $(FWT)/qshade-fwt-host-small \
            $(FWT)/qshade-count.so $(FWT)/qshade-mmio.so
fwt-size-images: $(FWT_SIZE_IMAGES) $(FWT)/stm32f411/test.elf
firmware: deps
	@$(MAKE) --no-print-directory -j$(JOBS) fwt-images

# name:elf:qemu:machine:set (set: full | small | fault)
FWT_RUNS := m0plus:$(FWT)/m0plus/test.elf:qemu-system-arm:mps2-an385:full \
            m0plus-microbit:$(FWT)/m0plus/test-microbit.elf:qemu-system-arm:microbit:small \
            m3:$(FWT)/m3/test.elf:qemu-system-arm:mps2-an385:full \
            m4:$(FWT)/m4/test.elf:qemu-system-arm:mps2-an386:full \
            m7:$(FWT)/m7/test.elf:qemu-system-arm:mps2-an500:full \
            m33:$(FWT)/m33/test.elf:qemu-system-arm:mps2-an505:full \
            m55:$(FWT)/m55/test.elf:qemu-system-arm:mps3-an547:full \
            m55mve:$(FWT)/m55mve/test.elf:qemu-system-arm:mps3-an547:full \
            m55mve-simd-exact:$(FWT)/m55mve/simd-exact.elf:qemu-system-arm:mps3-an547:self \
            rv32:$(FWT)/rv32/test.elf:qemu-system-riscv32:virt:full \
            m0plus-microbit-fault:$(FWT)/m0plus/fault.elf:qemu-system-arm:microbit:fault \
            m3-fault:$(FWT)/m3/fault.elf:qemu-system-arm:mps2-an385:fault \
            m33-fault:$(FWT)/m33/fault.elf:qemu-system-arm:mps2-an505:fault \
            m55-fault:$(FWT)/m55/fault.elf:qemu-system-arm:mps3-an547:fault \
            rv32-fault:$(FWT)/rv32/fault.elf:qemu-system-riscv32:virt:fault \
            m0plus-hal:$(FWT)/m0plus/hal.elf:qemu-system-arm:mps2-an385:self \
            m3-hal:$(FWT)/m3/hal.elf:qemu-system-arm:mps2-an385:self \
            m4-hal:$(FWT)/m4/hal.elf:qemu-system-arm:mps2-an386:self \
            m7-hal:$(FWT)/m7/hal.elf:qemu-system-arm:mps2-an500:self \
            m33-hal:$(FWT)/m33/hal.elf:qemu-system-arm:mps2-an505:self \
            stm32f411-panel:$(FWT)/stm32f411/panel-run.elf:qemu-system-arm:netduinoplus2:stm32
firmware-test: firmware
	@bash $(FWT_DIR)/check_images.sh $(FWT_TEST_IMAGES) $(FWT_COUNT_IMAGES) \
	  $(foreach c,$(FWT_CPUS) m55mve,$(FWT)/$(c)/lib-all-O2/libqshade.a) $(FWT_HAL_LIBS)
	@cmp -s <($(FWT)/qshade-fwt-host) <($(FWT)/qshade-fwt-host-small) \
	  && echo "firmware-test: ok   host with QS_CFG_SHADE_FUSED_LOOPS 0: every checksum equal" \
	  || { echo "firmware-test: FAILED: QS_CFG_SHADE_FUSED_LOOPS 0 changes checksums"; exit 1; }
	@bash $(FWT_DIR)/run.sh $(FWT) $(FWT)/qshade-fwt-host $(FWT_RUNS)

size: deps
	@$(MAKE) --no-print-directory -j$(JOBS) fwt-size-images
	@bash $(FWT_DIR)/check_images.sh $(FWT_SIZE_IMAGES) \
	  $(foreach c,$(FWT_CPUS),$(foreach p,$(FWT_PROFILES),$(FWT)/$(c)/lib-$(p)-Os/libqshade.a)) \
	  || echo "size: (a report: the sizes follow anyway)"
	@bash $(FWT_DIR)/size.sh $(FWT) "$(FWT_CPUS)" "$(FWT_PROFILES)"

FWT_QEMU_m0plus := qemu-system-arm:mps2-an385
FWT_QEMU_m3 := qemu-system-arm:mps2-an385
FWT_QEMU_m4 := qemu-system-arm:mps2-an386
FWT_QEMU_m7 := qemu-system-arm:mps2-an500
FWT_QEMU_m33 := qemu-system-arm:mps2-an505
FWT_QEMU_m55 := qemu-system-arm:mps3-an547
FWT_QEMU_m55mve := qemu-system-arm:mps3-an547
FWT_QEMU_m55mve-nosimd := qemu-system-arm:mps3-an547
FWT_QEMU_rv32 := qemu-system-riscv32:virt
count-arm: firmware $(foreach t,$(FWT_COUNT_TARGETS),$(FWT)/$(t)/count.elf)
	@bash $(FWT_DIR)/count.sh $(FWT)/count $(FWT)/qshade-count.so \
	  $(foreach t,$(FWT_COUNT_TARGETS),$(t):$(FWT)/$(t)/count.elf:$(FWT_QEMU_$(t)))
