# SPDX-License-Identifier: MIT
# qshade - the one entry point.  `make` | `make test` | `make demo` | `make check-freestanding`
# Layout: firmware/ (freestanding core) <- hal/ <- sim/, tests/ (host).  Outputs in build/.

.DEFAULT_GOAL := all
SHELL := /bin/bash
B := build
CC ?= cc
JOBS ?= 2

# Debian packages the host build and the tests need (installed by `make deps` as root).
DEB_PKGS := build-essential libcmocka-dev libpng-dev pkg-config gcc-arm-none-eabi \
            binutils-arm-none-eabi libnewlib-arm-none-eabi valgrind libassimp-dev assimp-testmodels \
            gnuplot-nox
# OpenSSL 3 (libcrypto): only tests/unit/cmac/test_cmac.c and tests/unit/auth/test_auth.c link
# it, as the reference CMAC
DEB_PKGS += libssl-dev
# firmware targets (tests/firmware/firmware.mk): cross compilers and QEMU
DEB_PKGS += gcc-riscv64-unknown-elf binutils-riscv64-unknown-elf qemu-system-arm qemu-system-misc
# aarch64 Linux (tests/arm64/arm64.mk): cross compiler, its libc, qemu-user
DEB_PKGS += gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
# real-kernel tests (tests/kernel/kernel.mk): QEMU and what goes into the guest
DEB_PKGS += qemu-system-x86 busybox-static can-utils gpiod libgpiod-dev cpio
# hal/linux GPIO backend (libgpiod 1.6, v1 API)
DEB_PKGS += libgpiod-dev
# the bench's peer renderer (make bench: sim/bench/peer_osmesa.c): Mesa's llvmpipe via OSMesa
DEB_PKGS += libosmesa6-dev
# an outside project's build (tests/consumer/check.sh: CMakeLists.txt, pkg-config)
DEB_PKGS += cmake

WARN := -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Wstrict-prototypes \
        -Wmissing-prototypes -Wundef -Wcast-align -Wvla
FW_INC := -Ifirmware/include -Ifirmware/config
FW_SRC := $(sort $(shell find firmware/src -name '*.c'))
FW_HDR := $(wildcard firmware/include/qshade/*.h firmware/include/qshade/*.def firmware/config/*.h \
          firmware/config/profiles/*.h) $(shell find firmware/src -name '*.h')

# Host library: optimized (tools, demo, bench) and sanitized (tests).
HOST_CFLAGS := -std=c11 -O2 -g $(WARN) $(FW_INC)
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
SAN_CFLAGS := -std=c11 -O1 -g $(WARN) $(FW_INC) $(SAN_FLAGS)

# Optional libraries of the host code (sim/image.c: libpng, sim/mesh_import.c: assimp): 1 links
# it in, 0 leaves it out; by default, whatever pkg-config finds. Without libpng the tools write
# and read PPM/PGM only, without assimp they take procedural meshes and .qsm blobs only; asking
# for a .png or a model file then fails with a message naming the missing library.
ifeq ($(origin WITH_PNG),undefined)
WITH_PNG := $(shell pkg-config --exists libpng 2>/dev/null && echo 1 || echo 0)
endif
ifeq ($(origin WITH_ASSIMP),undefined)
WITH_ASSIMP := $(shell pkg-config --exists assimp 2>/dev/null && echo 1 || echo 0)
endif
ifneq ($(filter-out 0 1,$(WITH_PNG) $(WITH_ASSIMP)),)
$(error WITH_PNG and WITH_ASSIMP take 0 or 1)
endif

# The Linux HAL (spidev, libgpiod, SocketCAN, CAN_ISOTP, POSIX time) is libqshade_linux.a, needing
# only libc and libgpiod; the simulated bus (hal/sim) goes with the host code in libqshade_sim.a.
# libqshade_host.a: the few host pieces qshade-panel and qshade-node use (options, PPM/PNG,
# meshes, the simulated bus and glass, the key and freshness files), so those two build
# without the rest of sim/.
LINUX_SRC := $(sort $(wildcard hal/linux/*.c))
HAL_SIM_SRC := $(sort $(wildcard hal/sim/*.c))
SIM_SRC := $(sort $(wildcard sim/*.c)) $(HAL_SIM_SRC)
HOST_SRC := sim/cli.c sim/image.c sim/keyfile.c sim/mesh.c sim/mesh_import.c sim/panel_sim.c sim/scene_defs.c \
            $(HAL_SIM_SRC)
SIM_HDR := $(wildcard sim/*.h hal/*/*.h)
SIM_CFLAGS_EXTRA := -Isim -Ihal/sim -Ihal/linux $(if $(filter 1,$(WITH_PNG)),$(shell pkg-config --cflags libpng 2>/dev/null)) \
                    -DQSIM_WITH_PNG=$(WITH_PNG) -DQSIM_WITH_ASSIMP=$(WITH_ASSIMP)
SIM_LIBS := $(if $(filter 1,$(WITH_PNG)),$(shell pkg-config --libs libpng 2>/dev/null || echo -lpng)) \
            $(if $(filter 1,$(WITH_ASSIMP)),-lassimp) -lm

# every sim/tools/qshade_NAME.c is a tool build/qshade-NAME (underscores become hyphens)
TOOL_SRC := $(sort $(wildcard sim/tools/qshade_*.c))
TOOLS := $(foreach t,$(TOOL_SRC),$(B)/$(subst _,-,$(basename $(notdir $(t)))))
TEST_SRC := $(sort $(shell find tests/unit -name 'test_*.c'))
# unit tests may reach firmware internals (-Ifirmware/src: "shade/kernel/span.h") and the
# shared test headers (test_rng.h)
TEST_INC := -Ifirmware/src -Itests/unit
TEST_HDR := $(shell find tests/unit -name '*.h')
TEST_BIN := $(patsubst tests/unit/%.c,$(B)/san/tests/%,$(TEST_SRC))

.PHONY: all deps test unit-tests demo check-freestanding clean bench-foundation fuzz check-layering check-registry
all: $(B)/libqshade.a $(B)/libqshade_linux.a $(B)/libqshade_sim.a $(TOOLS)

# ---- dependencies --------------------------------------------------------------------
# install_pkgs(LIST): the missing ones of LIST via apt-get as root, else the exact command
define install_pkgs
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "deps: installing$$missing"; \
	    export DEBIAN_FRONTEND=noninteractive; \
	    (apt-get update -qq && apt-get install -y -qq --no-install-recommends $$missing) >$(B).deps.log 2>&1 \
	      || { tail -20 $(B).deps.log; echo "deps: apt-get failed"; exit 1; }; \
	  else \
	    echo "deps: missing Debian packages. Run:"; \
	    echo "  sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi
endef
deps:
	$(call install_pkgs,$(DEB_PKGS))
# the demo needs only a compiler, libpng and assimp
DEMO_PKGS := build-essential libpng-dev pkg-config libassimp-dev
.PHONY: deps-demo
deps-demo:
	$(call install_pkgs,$(DEMO_PKGS))

# ---- host libraries --------------------------------------------------------------------
$(B)/obj/%.o: %.c $(FW_HDR) $(SIM_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(HOST_CFLAGS) $(SIM_CFLAGS_EXTRA) -c $< -o $@
$(B)/san/obj/%.o: %.c $(FW_HDR) $(SIM_HDR) $(TEST_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(SAN_CFLAGS) $(SIM_CFLAGS_EXTRA) $(if $(filter tests/%,$<),$(TEST_INC)) -c $< -o $@

# the objects that depend on WITH_PNG / WITH_ASSIMP are rebuilt when either changes
HOST_FEATURES := png=$(WITH_PNG) assimp=$(WITH_ASSIMP)
$(B)/host-features: FORCE
	@mkdir -p $(B); [ "$$(cat $@ 2>/dev/null)" = "$(HOST_FEATURES)" ] || echo "$(HOST_FEATURES)" >$@
$(foreach d,obj san/obj,$(B)/$(d)/sim/image.o $(B)/$(d)/sim/mesh_import.o): $(B)/host-features
.PHONY: FORCE
FORCE:

$(B)/libqshade.a: $(patsubst %.c,$(B)/obj/%.o,$(FW_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/libqshade_linux.a: $(patsubst %.c,$(B)/obj/%.o,$(LINUX_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/libqshade_host.a: $(patsubst %.c,$(B)/obj/%.o,$(HOST_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/libqshade_sim.a: $(patsubst %.c,$(B)/obj/%.o,$(SIM_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/san/libqshade.a: $(patsubst %.c,$(B)/san/obj/%.o,$(FW_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/san/libqshade_linux.a: $(patsubst %.c,$(B)/san/obj/%.o,$(LINUX_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/san/libqshade_host.a: $(patsubst %.c,$(B)/san/obj/%.o,$(HOST_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/san/libqshade_sim.a: $(patsubst %.c,$(B)/san/obj/%.o,$(SIM_SRC))
	@rm -f $@; ar rcs $@ $^

# tools: build/qshade-foo-bar from sim/tools/qshade_foo_bar.c with libqshade_sim.a and the Linux
# HAL. qshade-panel and qshade-node (PANEL_TOOLS) link libqshade_host.a instead, and -lgpiod:
# with WITH_PNG=0 WITH_ASSIMP=0 they need only a C compiler and libgpiod (`make panel-tools`).
.SECONDEXPANSION:
PANEL_TOOLS := qshade-panel qshade-node
$(B)/qshade-%: $(B)/obj/sim/tools/qshade_$$(subst -,_,$$*).o $(B)/libqshade_sim.a $(B)/libqshade_linux.a $(B)/libqshade.a
	$(CC) -o $@ $^ $(SIM_LIBS)
$(B)/san/qshade-%: $(B)/san/obj/sim/tools/qshade_$$(subst -,_,$$*).o $(B)/san/libqshade_sim.a $(B)/san/libqshade_linux.a $(B)/san/libqshade.a
	$(CC) $(SAN_FLAGS) -o $@ $^ $(SIM_LIBS)
$(addprefix $(B)/,$(PANEL_TOOLS)): $(B)/qshade-%: $(B)/obj/sim/tools/qshade_%.o $(B)/libqshade_host.a $(B)/libqshade_linux.a $(B)/libqshade.a
	$(CC) -o $@ $^ $(SIM_LIBS) -lgpiod
$(addprefix $(B)/san/,$(PANEL_TOOLS)): $(B)/san/qshade-%: $(B)/san/obj/sim/tools/qshade_%.o $(B)/san/libqshade_host.a $(B)/san/libqshade_linux.a $(B)/san/libqshade.a
	$(CC) $(SAN_FLAGS) -o $@ $^ $(SIM_LIBS) -lgpiod

# just the panel and node tools (a Raspberry Pi with a C compiler and libgpiod-dev; add
# WITH_PNG=0 WITH_ASSIMP=0 to leave libpng and assimp out where they are installed)
.PHONY: panel-tools
panel-tools:
	@$(MAKE) --no-print-directory -j$(JOBS) $(addprefix $(B)/,$(PANEL_TOOLS))

# ---- install -------------------------------------------------------------------------------
# make install [PREFIX=/usr/local] [DESTDIR=] [INSTALL_TOOLS="qshade-panel qshade-node"]:
#   include/      qshade.h, qshade/*.h (with the qshade_config.h the library was built with:
#                 every default), qshade_linux.h
#   lib/          libqshade.a, libqshade_linux.a, pkgconfig/qshade.pc and qshade_linux.pc
#                 (relocatable), cmake/qshade/ (find_package(qshade): qshade::qshade, qshade::linux)
#   bin/          the tools (INSTALL_TOOLS, default all of them)
# install-lib and install-tools do one half each; uninstall removes what install writes. A
# profile or a method set: build with CMake (docs/adopting.md).
PREFIX ?= /usr/local
DESTDIR ?=
INSTALL_TOOLS ?= $(notdir $(TOOLS))
QS_VERSION := $(shell sed -n 's/^\#define QS_VERSION_STRING "\(.*\)"/\1/p' firmware/include/qshade/version.h)
I_INC := $(DESTDIR)$(PREFIX)/include
I_LIB := $(DESTDIR)$(PREFIX)/lib
I_BIN := $(DESTDIR)$(PREFIX)/bin
I_PC := $(I_LIB)/pkgconfig
I_CMAKE := $(I_LIB)/cmake/qshade
PUB_HDR := $(sort $(wildcard firmware/include/qshade/*.h firmware/include/qshade/*.def))
# the .pc templates are CMake's (configure_file): the same values by sed
PC_SED := sed -e 's|@QSHADE_PC_UP@|../..|' -e 's|@CMAKE_INSTALL_LIBDIR@|lib|' \
              -e 's|@CMAKE_INSTALL_INCLUDEDIR@|include|' -e 's|@PROJECT_VERSION@|$(QS_VERSION)|'
.PHONY: install install-lib install-tools uninstall
install: install-lib install-tools
install-lib: $(B)/libqshade.a $(B)/libqshade_linux.a
	install -d $(I_INC)/qshade $(I_PC) $(I_CMAKE)
	install -m 644 $(PUB_HDR) $(I_INC)/qshade/
	printf '/* SPDX-License-Identifier: MIT */\n/* qshade_config.h of this installation (make install): libqshade.a was built with every\n * default of qshade/config.h, so nothing is set here. */\n' >$(I_INC)/qshade/qshade_config.h
	install -m 644 firmware/include/qshade.h hal/linux/qshade_linux.h $(I_INC)/
	install -m 644 $(B)/libqshade.a $(B)/libqshade_linux.a $(I_LIB)/
	$(PC_SED) firmware/qshade.pc.in >$(I_PC)/qshade.pc
	$(PC_SED) hal/linux/qshade_linux.pc.in >$(I_PC)/qshade_linux.pc
	install -m 644 cmake/qshadeConfig-make.cmake $(I_CMAKE)/qshadeConfig.cmake
	sed -e 's|@VERSION@|$(QS_VERSION)|' -e 's|@MAJOR@|$(word 1,$(subst ., ,$(QS_VERSION)))|' \
	    -e 's|@MINOR@|$(word 2,$(subst ., ,$(QS_VERSION)))|' cmake/qshadeConfigVersion-make.cmake.in \
	    >$(I_CMAKE)/qshadeConfigVersion.cmake
install-tools: $(addprefix $(B)/,$(INSTALL_TOOLS))
	install -d $(I_BIN)
	install -m 755 $^ $(I_BIN)/
uninstall:
	rm -f $(addprefix $(I_INC)/qshade/,$(notdir $(PUB_HDR)) qshade_config.h) $(I_INC)/qshade.h $(I_INC)/qshade_linux.h \
	  $(I_LIB)/libqshade.a $(I_LIB)/libqshade_linux.a $(I_PC)/qshade.pc $(I_PC)/qshade_linux.pc \
	  $(I_CMAKE)/qshadeConfig.cmake $(I_CMAKE)/qshadeConfigVersion.cmake $(addprefix $(I_BIN)/,$(notdir $(TOOLS)))
	-rmdir $(I_INC)/qshade $(I_CMAKE) $(I_LIB)/cmake $(I_PC) 2>/dev/null; true

# ---- tests -------------------------------------------------------------------------------
# every public header as C++, linked against the C library (extern "C"): tests/cxx/cxx_link.cpp
CXX ?= g++
.PHONY: cxx-link
cxx-link: $(B)/cxx-link
	@$(B)/cxx-link
$(B)/cxx-link: tests/cxx/cxx_link.cpp firmware/include/qshade.h $(FW_HDR) $(B)/libqshade.a
	$(CXX) -std=c++17 -Wall -Wextra -Wpedantic -Werror $(FW_INC) $< $(B)/libqshade.a -o $@

# libraries one test needs beyond cmocka and the sim's: TEST_LIBS_<path under tests/unit>
TEST_LIBS_cmac/test_cmac := -lcrypto
# test_auth: OpenSSL's CMAC as the reference, and the AES block function wrapped to count the
# blocks each call spends (cmac.c's calls into aes128.c go through __wrap_, the test's counter)
TEST_LIBS_auth/test_auth := -lcrypto -Wl,--wrap=qs_aes128_encrypt_slices
# test_node_auth: the AES blocks each refused message costs (the same wrap)
TEST_LIBS_proto/test_node_auth := -Wl,--wrap=qs_aes128_encrypt_slices
# test_node_auth_bus: the AES blocks the node spends per message and per reply on the bus
TEST_LIBS_proto/test_node_auth_bus := -Wl,--wrap=qs_aes128_encrypt_slices
$(B)/san/tests/%: $(B)/san/obj/tests/unit/%.o $(B)/san/libqshade_sim.a $(B)/san/libqshade.a
	@mkdir -p $(dir $@)
	$(CC) $(SAN_FLAGS) -o $@ $^ -lcmocka $(SIM_LIBS) $(TEST_LIBS_$*)

unit-tests: $(TEST_BIN) $(B)/san/qshade-sim
	@fail=0; for t in $(TEST_BIN); do \
	  echo "== $$t"; $$t || fail=1; \
	done; exit $$fail

test: deps
	@$(MAKE) --no-print-directory check-layering check-registry check-config
	@$(MAKE) --no-print-directory -j$(JOBS) $(TEST_BIN) $(B)/san/qshade-sim $(TOOLS)
	@$(MAKE) --no-print-directory unit-tests
	@QS_SIM=$(B)/san/qshade-sim bash tests/cli/run.sh
	@QS_SIM=$(B)/san/qshade-sim bash tests/cli/render.sh
	@$(MAKE) --no-print-directory $(B)/san/qshade-panel && QS_PANEL=$(B)/san/qshade-panel bash tests/cli/panel.sh
	@bash tests/consumer/panel_tools.sh
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/san/qshade-can $(B)/san/qshade-node $(B)/qshade-mesh && \
	  QS_CAN=$(B)/san/qshade-can QS_SIM=$(B)/san/qshade-sim QS_NODE=$(B)/san/qshade-node \
	  QS_MESH=$(B)/qshade-mesh bash tests/cli/can.sh
	@$(MAKE) --no-print-directory $(B)/san/qshade-mesh && QS_MESH=$(B)/san/qshade-mesh bash tests/cli/mesh.sh
	@$(MAKE) --no-print-directory -j$(JOBS) $(subst $(B)/,$(B)/san/,$(TOOLS)) && QS_BIN=$(B)/san bash tests/cli/conventions.sh
	@$(MAKE) --no-print-directory check-profile
	@$(MAKE) --no-print-directory cxx-link
	@bash tests/consumer/check.sh
	@bash tests/consumer/cortex_m.sh
	@bash tests/license/check.sh
	@bash tests/docs/protocol_tables.sh && bash tests/docs/plant_test.sh
	@$(MAKE) --no-print-directory check-freestanding
	@bash tests/freestanding/plant_test.sh
	@bash tests/ct/check.sh
	@$(MAKE) --no-print-directory fuzz-short
	@$(MAKE) --no-print-directory firmware-test
	@$(MAKE) --no-print-directory test-arm64    # skips (says why) without the aarch64 cross compiler or qemu-aarch64
	@$(MAKE) --no-print-directory test-kernel   # skips (says why) unless root or the packages are there
	@echo "make test: all suites passed"

# ---- structure ---------------------------------------------------------------------------
# the firmware's module order (tests/layering/modules.txt): no upward include, no include
# circle; the one method list (qshade/methods.def) against its config defaults, entries, the
# README, the bench report, the protocol's METHOD codes and the docs. Each check is shown to
# fail on planted faults.
.PHONY: check-layering check-registry check-config
check-layering:
	@bash tests/layering/check.sh
	@bash tests/layering/plant_test.sh
check-registry:
	@bash tests/registry/check.sh
	@bash tests/registry/plant_test.sh
# the config's range checks at their limits (tests/config/check.sh)
check-config:
	@bash tests/config/check.sh
# a minimal build per product (qshade-sim profile's qshade_config.h) draws every frame of its
# scenes as the full build does, and the check catches a config missing a method
# (tests/profile/check.sh, plant_test.sh)
.PHONY: check-profile
check-profile: $(B)/qshade-sim
	@QS_SIM=$(B)/qshade-sim PROFILE_ASSIMP=$(WITH_ASSIMP) bash tests/profile/check.sh
	@QS_SIM=$(B)/qshade-sim PROFILE_ASSIMP=$(WITH_ASSIMP) bash tests/profile/plant_test.sh

# ---- constant time -----------------------------------------------------------------------
# AES-128 / AES-CMAC under valgrind's memcheck with key, message and tag marked secret: no
# branch and no address may depend on them (tests/ct/check.sh, with a planted leak it catches)
.PHONY: check-ct
check-ct:
	@bash tests/ct/check.sh

# ---- freestanding proof ------------------------------------------------------------------
check-freestanding: deps
	@bash tests/freestanding/check.sh
	@echo "check-freestanding: again at -Os (struct copies may become memcpy calls there):"
	@M0_OPT=-Os OUT=$(B)/freestanding-os bash tests/freestanding/check.sh
	@echo "check-freestanding: profile gouraud_only:"
	@QS_CONFIG_FILE=profiles/gouraud_only.h OUT=$(B)/freestanding-gouraud bash tests/freestanding/check.sh

# ---- demo --------------------------------------------------------------------------------
demo: deps-demo
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-sim
	$(B)/qshade-sim demo -o $(B)/demo.png

# instructions per shaded pixel (callgrind) for the foundation methods; prints a table
bench-foundation: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-bench
	@bash sim/bench/callgrind_foundation.sh $(B)/qshade-bench
# x86-64 instructions per covered pixel of sphere-bench's convex sphere with and without its
# z-buffer (callgrind; docs/scene-cost.md, "depth"); the Cortex-M rows come from make count-arm
.PHONY: bench-depth
bench-depth: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-bench
	@QS_BENCH_JOBS=$(JOBS) bash sim/bench/callgrind_depth.sh $(B)/qshade-bench
# x86-64 instructions per call of qshade/auth.h (callgrind; docs/protocol-auth.md, "Cost")
.PHONY: bench-auth
bench-auth: $(B)/libqshade.a
	@bash sim/bench/callgrind_auth.sh $(B)/libqshade.a
# bytes, frames and bus time an authenticated message adds, classic CAN and CAN FD, and the
# rate of forged messages the bus carries (sim/bench/auth_bus.c; docs/protocol-auth.md, 9 and 10)
.PHONY: bench-auth-bus
bench-auth-bus: $(B)/bench/auth/auth_bus
	@$(B)/bench/auth/auth_bus | tee $(B)/bench/auth/auth-bus.md
$(B)/bench/auth/auth_bus: sim/bench/auth_bus.c $(FW_HDR) $(B)/libqshade.a
	@mkdir -p $(dir $@)
	$(CC) $(HOST_CFLAGS) -Werror -o $@ $< $(B)/libqshade.a
# flash and RAM of the authenticated mode on Cortex-M0+ and M4, -Os and -O2 (sim/bench/auth_size.sh)
.PHONY: bench-auth-size
bench-auth-size: $(foreach c,m0plus m4,$(foreach o,-Os -O2,$(B)/fw/$(c)/lib-all$(o)/libqshade.a))
	@bash sim/bench/auth_size.sh $(B)/fw

# flash and RAM of a minimal build per product (qshade-sim profile) against the full build,
# Cortex-M0+ and M4 at -Os (sim/bench/profile_size.sh; docs/scene-cost.md)
.PHONY: bench-profile
bench-profile: $(foreach c,m0plus m4,$(B)/fw/$(c)/lib-all-Os/libqshade.a) $(B)/qshade-sim
	@bash sim/bench/profile_size.sh $(B)/fw $(B)/qshade-sim

# specular implementations: fit, measure every n = 1..1000 (errors + callgrind costs);
# spec-table regenerates firmware/src/specular/spec_{fit,table}.h, spec-report also docs/specular.md
SPEC_FIT := firmware/src/specular/spec_fit.h
.PHONY: spec-table spec-report
spec-table spec-report: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-spec
	@$(B)/qshade-spec fit $(SPEC_FIT)
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-spec
	@$(B)/qshade-spec report --jobs $(JOBS) --table firmware/src/specular/spec_table.h \
	  $(if $(filter spec-report,$@),--docs docs/specular.md --plots docs/specular)

# libFuzzer targets (clang), tests/fuzz/fuzz_NAME.c with seeds in tests/fuzz/corpus_NAME (none for
# raster). The firmware (and the sim sources a target needs) is compiled once with the fuzzer's
# coverage and sanitizers into build/fuzz/obj; each target links its harness against that.
# Runs write new inputs into build/fuzz/corpus_NAME, never into tests/ (the committed seeds are
# read as a second corpus directory).
FUZZ_TARGETS := raster script isotp proto node candump blob bands auth node_auth
FUZZ_FLAGS := -std=c11 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all $(FW_INC) -Isim
FUZZ_CC := clang $(FUZZ_FLAGS) -fsanitize=fuzzer
FUZZ_BIN := $(addprefix $(B)/fuzz/fuzz_,$(FUZZ_TARGETS))
FUZZ_OBJ_script := $(B)/fuzz/obj/sim/script.o
FUZZ_OBJ_candump := $(B)/fuzz/obj/sim/candump.o
FUZZ_LIBS_script := -lm
# fuzz_node_auth counts the AES blocks the node spends per message and per reply
FUZZ_LIBS_node_auth := -Wl,--wrap=qs_aes128_encrypt_slices
.SECONDARY: $(FUZZ_OBJ_script) $(FUZZ_OBJ_candump)
# fuzz_candump keeps the simulated node's large blocks across inputs (see there)
$(B)/fuzz/obj/sim/candump.o: FUZZ_DEFS := -Dmalloc=qsim_fuzz_malloc -Dcalloc=qsim_fuzz_calloc -Dfree=qsim_fuzz_free
$(B)/fuzz/obj/%.o: %.c $(FW_HDR) $(SIM_HDR)
	@mkdir -p $(dir $@)
	clang $(FUZZ_FLAGS) $(FUZZ_DEFS) -fsanitize=fuzzer-no-link -c $< -o $@
$(B)/fuzz/libqshade_fuzz.a: $(patsubst %.c,$(B)/fuzz/obj/%.o,$(FW_SRC))
	@rm -f $@; ar rcs $@ $^
$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_util.h $$(FUZZ_OBJ_$$*) $(B)/fuzz/libqshade_fuzz.a $(FW_HDR) $(SIM_HDR)
	$(FUZZ_CC) $(WARN) -o $@ $< $(FUZZ_OBJ_$*) $(B)/fuzz/libqshade_fuzz.a $(FUZZ_LIBS_$*)

# build every target and run each for FUZZ_SECONDS
FUZZ_SECONDS ?= 60
.PHONY: fuzz fuzz-build fuzz-short fuzz-long fuzz-seeds
fuzz-build: $(FUZZ_BIN)
	@true
fuzz:
	@$(MAKE) --no-print-directory -j$(JOBS) fuzz-build
	@for f in $(FUZZ_TARGETS); do \
	  mkdir -p $(B)/fuzz/corpus_$$f && \
	  $(B)/fuzz/fuzz_$$f -max_total_time=$(FUZZ_SECONDS) $(B)/fuzz/corpus_$$f \
	    $$(test -d tests/fuzz/corpus_$$f && echo tests/fuzz/corpus_$$f) || exit 1; \
	done

# A short bounded run of the protocol, node, candump, blob, band and authentication fuzzers (part
# of `make test`): the seed corpus (with the regression inputs) and then FUZZ_SHORT_RUNS_NAME new
# inputs or FUZZ_SHORT_SECONDS each, whichever comes first (build/fuzz/short_NAME starts empty
# each time, so the run is the same every time); skipped with a message if clang is absent. The
# counts keep each of node, node_auth, candump, blob and bands to a few seconds on one core.
FUZZ_SHORT_RUNS ?= 300000
FUZZ_SHORT_SECONDS ?= 20
FUZZ_SHORT := isotp proto node candump blob bands auth node_auth
FUZZ_SHORT_RUNS_isotp = $(FUZZ_SHORT_RUNS)
FUZZ_SHORT_RUNS_proto = $(FUZZ_SHORT_RUNS)
FUZZ_SHORT_RUNS_node ?= 40000
FUZZ_SHORT_RUNS_candump ?= 4000
FUZZ_SHORT_RUNS_blob ?= 100000
FUZZ_SHORT_RUNS_auth ?= 20000
FUZZ_SHORT_RUNS_node_auth ?= 6000
FUZZ_SHORT_RUNS_bands ?= 8000
fuzz-short:
	@if ! command -v clang >/dev/null 2>&1; then \
	  echo "fuzz-short: skipped: clang not installed (apt-get install clang)"; exit 0; fi; \
	mkdir -p $(B)/fuzz && \
	$(MAKE) --no-print-directory -j$(JOBS) $(addprefix $(B)/fuzz/fuzz_,$(FUZZ_SHORT)) >$(B)/fuzz/build.log 2>&1 \
	  || { tail -30 $(B)/fuzz/build.log; echo "fuzz-short: build FAILED"; exit 1; }; \
	$(foreach f,$(FUZZ_SHORT),rm -rf $(B)/fuzz/short_$(f) && mkdir -p $(B)/fuzz/short_$(f) && \
	  $(B)/fuzz/fuzz_$(f) -runs=$(FUZZ_SHORT_RUNS_$(f)) -max_total_time=$(FUZZ_SHORT_SECONDS) -print_final_stats=1 \
	    -artifact_prefix=$(B)/fuzz/short_$(f)- $(B)/fuzz/short_$(f) tests/fuzz/corpus_$(f) 2>$(B)/fuzz/short_$(f).log \
	    || { tail -40 $(B)/fuzz/short_$(f).log; echo "fuzz-short: fuzz_$(f) FAILED"; exit 1; }; \
	  echo "fuzz-short: fuzz_$(f) $$(grep -o 'stat::number_of_executed_units: *[0-9]*' $(B)/fuzz/short_$(f).log | grep -o '[0-9]*$$') runs, no crash" &&) true

# Every target for FUZZ_LONG_SECONDS each, one after the other, on a copy of its seeds in
# build/fuzz/long/NAME; per target execs, coverage and crashes, the table in build/fuzz/long.txt
# (tests/fuzz/long.sh). Fails if any target crashed (artifacts in build/fuzz/long/).
FUZZ_LONG_SECONDS ?= 600
fuzz-long:
	@$(MAKE) --no-print-directory -j$(JOBS) fuzz-build
	@FUZZ_LONG_SECONDS=$(FUZZ_LONG_SECONDS) bash tests/fuzz/long.sh $(B)/fuzz $(FUZZ_TARGETS)

# Regenerate the seed corpora of node, node_auth, bands, blob and candump from the project's
# encoders and tools (tests/fuzz/gen_seeds.c, qshade-mesh, qshade-can --sim --log); writes into
# tests/.
fuzz-seeds: $(B)/qshade-mesh $(B)/qshade-can $(B)/libqshade.a
	@bash tests/fuzz/gen_seeds.sh $(B)

clean:
	rm -rf $(B) $(B).deps.log

# firmware on real targets: `make firmware | firmware-test | size | count-arm`
include tests/firmware/firmware.mk

# aarch64 Linux under qemu-user: `make arm64 | test-arm64` (docs/firmware-targets.md)
include tests/arm64/arm64.mk

# the speed/accuracy benchmark and report: `make bench [BENCH_ARGS=--quick]` (docs/tradeoffs.md)
-include sim/bench/bench.mk

# Linux backends on Debian's kernel under QEMU: `make test-kernel` (docs/kernel-tests.md)
include tests/kernel/kernel.mk

# line and branch coverage of firmware/: `make coverage` (docs/coverage.md)
include tests/coverage/coverage.mk
