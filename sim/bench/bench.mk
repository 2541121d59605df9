# SPDX-License-Identifier: MIT
# sim/bench/bench.mk - the speed/accuracy benchmark, included by the Makefile.
#
#   make bench [BENCH_ARGS=--quick]   build qshade-trade and qshade-bench, measure every method on
#                                     every scene (accuracy, callgrind, wall time; M4/M0+ counts
#                                     read from $(B)/fw/count or build/fw/count when `make
#                                     count-arm` has run, or run here with BENCH_ARGS=--arm),
#                                     regenerate docs/tradeoffs.md and docs/tradeoffs/*.png
#   make auto-table [AUTO_SAMPLES=N]  measure the auto method's costs and error bounds on the
#                                     compiled-in methods, rewrite firmware/src/shade/auto/auto_table.h
# Outputs of the runs under $(B)/bench/trade/ and $(B)/bench/autotable/.
BENCH_ARGS ?=
AUTO_SAMPLES ?= 8000

# the llvmpipe peer (sim/bench/peer_osmesa.c): libOSMesa, and the sim's PNG code for its image
# check. Built by bench.sh, which skips the peer (saying so in the report) without libOSMesa.
$(B)/qshade-peer-osmesa: sim/bench/peer_osmesa.c $(B)/libqshade_sim.a $(B)/libqshade.a
	$(CC) $(HOST_CFLAGS) $(SIM_CFLAGS_EXTRA) -o $@ $< $(B)/libqshade_sim.a $(B)/libqshade.a \
	  $(shell pkg-config --libs osmesa 2>/dev/null || echo -lOSMesa) \
	  $(shell pkg-config --libs libpng 2>/dev/null || echo -lpng) -lm

.PHONY: bench auto-table
bench: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-trade $(B)/qshade-bench
	@B=$(B) JOBS=$(JOBS) CC="$(CC)" bash sim/bench/bench.sh $(B)/qshade-trade $(B)/bench/trade $(BENCH_ARGS)

auto-table: deps
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-trade
	@QS_BENCH_JOBS=$(JOBS) bash sim/bench/auto_table.sh $(B)/qshade-trade $(B)/bench/autotable $(AUTO_SAMPLES)
	@$(MAKE) --no-print-directory -j$(JOBS) $(B)/qshade-trade
