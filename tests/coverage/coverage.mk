# SPDX-License-Identifier: MIT
# make coverage: line and branch coverage of firmware/ over the unit tests (gcc --coverage,
# gcovr from Debian), per file into docs/coverage.md; HTML with every line in build/cov/.
# Two builds of the firmware and the tests, no sanitizers (`make test` has them); the sim
# library is the ordinary build (only firmware/ is measured):
#  - build/cov: -O1 as shipped, every always_inline copy of a span kernel counted on its own;
#  - build/cov-src: -O0 with no inlining at all (always_inline turned into noinline by a
#    macro on the attribute's name), so each source branch is counted once, as it is written.
# report.py writes both totals and the per-file table into docs/coverage.md and fails when a
# line uncovered in build/cov-src has no reason in tests/coverage/uncovered.txt, or a reason
# there matches no uncovered line.
# About 3 minutes on 2 cores.
COV_CFLAGS = -std=c11 $(COV_OPT_$(1)) -g --coverage $(WARN) $(FW_INC)
COV_OPT_cov := -O1
COV_OPT_cov-src := -O0 -fno-inline -Dalways_inline=noinline
COV_KINDS := cov cov-src
COV_BIN := $(foreach k,$(COV_KINDS),$(patsubst tests/unit/%.c,$(B)/$(k)/tests/%,$(TEST_SRC)))

define cov_rules
$(B)/$(1)/obj/%.o: %.c $(FW_HDR) $(SIM_HDR) $(TEST_HDR)
	@mkdir -p $$(dir $$@)
	$(CC) $(call COV_CFLAGS,$(1)) $(SIM_CFLAGS_EXTRA) $$(if $$(filter tests/%,$$<),$(TEST_INC)) -c $$< -o $$@
$(B)/$(1)/libqshade.a: $(patsubst %.c,$(B)/$(1)/obj/%.o,$(FW_SRC))
	@rm -f $$@; ar rcs $$@ $$^
$(B)/$(1)/tests/%: $(B)/$(1)/obj/tests/unit/%.o $(B)/libqshade_sim.a $(B)/$(1)/libqshade.a
	@mkdir -p $$(dir $$@)
	$(CC) --coverage -o $$@ $$^ -lcmocka $(SIM_LIBS) $$(TEST_LIBS_$$*)
endef
$(foreach k,$(COV_KINDS),$(eval $(call cov_rules,$(k))))

.PHONY: coverage
coverage:
	@command -v gcovr >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then echo "coverage: installing gcovr"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends gcovr >$(B).cov-deps.log 2>&1 \
	      || { tail -5 $(B).cov-deps.log; exit 1; }; \
	  else echo "coverage: gcovr missing. Run:"; echo "  sudo apt-get install -y gcovr"; exit 1; fi; }
	@$(MAKE) --no-print-directory -j$(JOBS) $(COV_BIN) $(B)/san/qshade-sim
	@for k in $(COV_KINDS); do find $(B)/$$k -name '*.gcda' -delete; done
	@fail=0; for t in $(COV_BIN); do \
	  echo "coverage: $$t"; $$t >$$t.log 2>&1 || { tail -20 $$t.log; fail=1; }; \
	done; [ $$fail = 0 ] || { echo "coverage: a test failed"; exit 1; }
	@for k in $(COV_KINDS); do \
	  gcovr -r . --object-directory $(B)/$$k/obj $(B)/$$k/obj --filter 'firmware/' --exclude-unreachable-branches \
	    --json-summary-pretty --json-summary $(B)/$$k/summary.json --json $(B)/$$k/cov.json \
	    $$([ $$k = cov ] && echo --html-details $(B)/cov/index.html) --txt $(B)/$$k/summary.txt --print-summary || exit 1; \
	done
	@python3 tests/coverage/report.py $(B)/cov/summary.json $(B)/cov-src/summary.json $(B)/cov-src/cov.json \
	  tests/coverage/uncovered.txt >docs/coverage.md
	@echo "coverage: docs/coverage.md, build/cov/index.html"
