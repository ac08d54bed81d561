# SPDX-License-Identifier: Apache-2.0
# One Makefile. Goals:
#   make            build the programs into build/
#   make test       unit and integration tests (ASan + UBSan)
#   make check      everything CI runs: deps, format, static analysis, layers, cross, fuzz smoke, tests
#   make cross      control/ built freestanding for Cortex-M4F, purity proven
#   make layers     the include and link rules between folders (README, Layout)
#   make bench      benchmarks (not part of check)
#   make mutate     mutation testing of the safety-relevant files (slow, not part of check)
#   make fuzz       run the fuzzers for FUZZ_SECONDS each
#   make format     rewrite sources with clang-format
#
# Every folder below is one static library (two flavours: rel, san): its .c
# files are its modules, `ankle_*.c` files are program entries and stay out.
# A new module needs no line here; a new test (tests/<folder>/test_*.c) is
# found by name and links every library (the linker takes what it uses).
.DEFAULT_GOAL := all
# Objects made through pattern chains (tests, benchmarks, fuzzers) are kept.
.SECONDARY:

B        := build
CC       ?= cc
WARN     := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wformat=2 -Wvla -Wundef
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
CPPFLAGS := -I. -MMD -MP
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS_rel := $(CSTD) $(WARN) -O2 -g
CFLAGS_san := $(CSTD) $(WARN) -O1 -g $(SAN)
# control/ runs on a single-precision FPU: no silent double arithmetic there.
$(B)/rel/control/%.o $(B)/san/control/%.o: WARN += -Wdouble-promotion
EXT_LIBS := -Wl,--as-needed -lyaml -ljansson -lpthread -lm
FUZZ_SECONDS ?= 20

# ---- libraries: one per folder -----------------------------------------------
# In link order (a library may use only those after it; make layers checks it).
LIBS := sim fwlinux fwhost firmware hal control
control_DIRS  := control
hal_DIRS      := hal
firmware_DIRS := firmware
fwhost_DIRS   := firmware/host
fwlinux_DIRS  := firmware/linux
sim_DIRS      := $(sort $(dir $(wildcard sim_plant/*/*.c)))
lib_src = $(filter-out %/ankle_%.c,$(foreach d,$($(1)_DIRS),$(wildcard $(d:%/=%)/*.c)))
GEN_SRC := $(B)/gen/refdata_bovi.c
sim_EXTRA := $(GEN_SRC)
SOURCES := $(shell find control hal firmware sim_plant tools tests -name '*.[ch]' 2>/dev/null)

define lib_rule # flavour, library
$(B)/$(1)/lib/lib$(2).a: $(patsubst %.c,$(B)/$(1)/%.o,$(call lib_src,$(2)) $($(2)_EXTRA))
	@mkdir -p $$(dir $$@)
	@echo "AR $(1)  $$@"
	@rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach f,rel san,$(foreach l,$(LIBS),$(eval $(call lib_rule,$(f),$(l)))))
libs = $(foreach l,$(2),$(B)/$(1)/lib/lib$(l).a)

$(B)/rel/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "CC      $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_rel) -c $< -o $@
$(B)/san/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "CC san  $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_san) -c $< -o $@
$(B)/gen/refdata_bovi.c: sim_plant/analysis/data/bovi2011_adult_natural.csv tools/csv2c.awk
	@mkdir -p $(dir $@)
	@awk -f tools/csv2c.awk $< >$@.tmp && mv $@.tmp $@

# ---- programs ------------------------------------------------------------------
# NAME_MAIN: its entry file; NAME_LIBS: the libraries it may link. ankle-fw is
# the hardware build: no simulator library (make layers checks its link map).
PROGRAMS := ankle-fw ankle-mitemu ankle-sil ankle-walkopt ankle-profile ankle-fit ankle-candecode
ankle-fw_MAIN        := firmware/linux/ankle_fw.c
ankle-fw_LIBS        := fwlinux fwhost firmware hal control
ankle-mitemu_MAIN    := sim_plant/drives/ankle_mitemu.c
ankle-mitemu_LIBS    := sim hal control
ankle-sil_MAIN       := sim_plant/sil/ankle_sil.c
ankle-walkopt_MAIN   := tools/ankle_walkopt.c
ankle-profile_MAIN   := tools/ankle_profile.c
ankle-fit_MAIN       := tools/ankle_fit.c
ankle-candecode_MAIN := tools/ankle_candecode.c
SIM_LIBS := sim fwhost firmware hal control
prog_libs = $(or $($(1)_LIBS),$(SIM_LIBS))

define program_rule
$(B)/$(1): $(B)/rel/$(patsubst %.c,%.o,$($(1)_MAIN)) $(call libs,rel,$(call prog_libs,$(1)))
	@echo "LD      $$@"
	@$$(CC) $$(CFLAGS_rel) $$^ -o $$@ -Wl,-Map,$$@.map $$(EXT_LIBS)
endef
$(foreach p,$(PROGRAMS),$(eval $(call program_rule,$(p))))
TOOLS := $(addprefix $(B)/,$(PROGRAMS))

# Static binaries for the SocketCAN VM (no sanitizers: they do not link statically).
VM_PROGRAMS := ankle-fw ankle-mitemu
VM_BINS := $(B)/vm/bin/vmtest $(addprefix $(B)/vm/bin/,$(VM_PROGRAMS))
define vm_rule
$(B)/vm/bin/$(1): $(B)/rel/$(patsubst %.c,%.o,$($(1)_MAIN)) $(call libs,rel,$(call prog_libs,$(1)))
	@mkdir -p $$(dir $$@)
	@echo "LD vm   $$@"
	@$$(CC) -static $$^ -o $$@ -lyaml -lpthread -lm
endef
$(foreach p,$(VM_PROGRAMS),$(eval $(call vm_rule,$(p))))
$(B)/vm/bin/vmtest: $(B)/rel/tests/vm/vmtest.o $(call libs,rel,sim hal control)
	@mkdir -p $(dir $@)
	@echo "LD vm   $@"
	@$(CC) -static $^ -o $@ -lm

# ---- tests -----------------------------------------------------------------------
TEST_SRC  := $(filter-out tests/fuzz/% tests/vm/% tests/bench/%,$(shell find tests -name 'test_*.c'))
TEST_BINS := $(patsubst %.c,$(B)/%,$(TEST_SRC))
$(B)/tests/%: $(B)/san/tests/%.o $(call libs,san,$(LIBS))
	@mkdir -p $(dir $@)
	@echo "LD san  $@"
	@$(CC) $(CFLAGS_san) $^ -o $@ -lcmocka $(EXT_LIBS)
TEST_SCRIPTS := $(shell find tests -name 'test_*.sh' -not -path 'tests/vm/*' | sort) \
                tests/vm/test_socketcan.sh tests/vm/test_vm_harness.sh
# Test helpers that are not tests themselves.
$(B)/tests/firmware/linux/slow_open.so: tests/firmware/linux/slow_open.c
	@mkdir -p $(dir $@)
	@echo "LD so   $@"
	@$(CC) -shared -fPIC -O1 $(WARN) $< -o $@ -ldl
TEST_HELPERS := $(B)/tests/firmware/linux/slow_open.so

# ---- benchmarks ------------------------------------------------------------------
BENCH_BINS := $(patsubst tests/bench/%.c,$(B)/bench/%,$(wildcard tests/bench/bench_*.c))
$(B)/bench/%: $(B)/rel/tests/bench/%.o $(call libs,rel,$(LIBS))
	@mkdir -p $(dir $@)
	@echo "LD      $@"
	@$(CC) $(CFLAGS_rel) $^ -o $@ $(EXT_LIBS)

# ---- goals -----------------------------------------------------------------------
.PHONY: all sil test test-socketcan check cross layers bench mutate fuzz fuzz-run fuzz-smoke \
        format format-check lint deps-run deps-test clean run-tests profiles
all: deps-run
	@$(MAKE) --no-print-directory $(TOOLS)

deps-run:
	@tools/deps.sh run
deps-test:
	@tools/deps.sh test

test: deps-test
	@$(MAKE) --no-print-directory run-tests

run-tests: $(TEST_BINS) $(TOOLS) $(VM_BINS) $(TEST_HELPERS)
	@tools/run-tests.sh $(TEST_BINS) -- $(TEST_SCRIPTS)

test-socketcan: deps-test $(VM_BINS)
	@tests/vm/test_socketcan.sh

cross:
	@tools/check-purity.sh control $(B)/cross

layers: $(TOOLS)
	@tools/check-layers.sh . $(B)

# The main job: the SIL demo, default profile, against the built-in plant.
SIL_ARGS ?= --plant walker --profile profiles/pow.yaml --duration 30 --out $(B)/sil
sil: deps-run
	@$(MAKE) --no-print-directory $(B)/ankle-sil
	@$(B)/ankle-sil $(SIL_ARGS)

profiles: $(B)/ankle-fit
	$(B)/ankle-fit profiles

format:
	clang-format -i $(filter %.c %.h,$(SOURCES))
format-check:
	@clang-format --dry-run --Werror $(filter %.c %.h,$(SOURCES)) && echo "format: ok"

# ctuuninitvar: cppcheck 2.10 reports out-parameters that a callee fills as uninitialised reads.
lint:
	@cppcheck --quiet --error-exitcode=1 --enable=warning,portability,performance \
	  --std=c11 --inline-suppr -I. --suppress=missingIncludeSystem --suppress=ctuuninitvar \
	  $(filter %.c,$(SOURCES)) && echo "cppcheck: ok"

check: deps-test
	@$(MAKE) --no-print-directory format-check lint layers cross fuzz-smoke run-tests

bench: $(BENCH_BINS) $(B)/ankle-sil $(B)/ankle-fw $(B)/ankle-mitemu
	@tools/deps.sh bench
	@for b in $(BENCH_BINS); do $$b || exit 1; done
	@tests/bench/bench_m4.sh
	@tests/bench/bench_sil.sh
	@tests/bench/bench_walker.sh
	@tests/bench/bench_fw_loop.sh

mutate: deps-test
	@tools/mutate.sh

clean:
	rm -rf $(B)

# ---- fuzzing (clang libFuzzer + ASan + UBSan) ---------------------------------------
# The same libraries, built once more by clang with fuzzer instrumentation.
FUZZ_CC     := clang
FUZZ_CFLAGS := $(CSTD) -I. -O1 -g -fsanitize=fuzzer-no-link,address,undefined \
               -fno-sanitize-recover=all
FUZZ_SMOKE_SECONDS ?= 8
FUZZERS := $(sort $(patsubst tests/fuzz/%.c,%,$(wildcard tests/fuzz/fuzz_*.c)))
FUZZ_BINS := $(addprefix $(B)/fuzz/,$(FUZZERS))
$(B)/fuzz/obj/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "CC fuzz $<"
	@$(FUZZ_CC) $(FUZZ_CFLAGS) -MMD -MP -c $< -o $@
$(B)/fuzz/lib/libfuzz.a: $(patsubst %.c,$(B)/fuzz/obj/%.o,$(foreach l,$(LIBS),$(call lib_src,$(l))) $(GEN_SRC))
	@mkdir -p $(dir $@)
	@rm -f $@ && ar rcs $@ $^
$(B)/fuzz/%: $(B)/fuzz/obj/tests/fuzz/%.o $(B)/fuzz/lib/libfuzz.a
	@echo "FUZZ LD $@"
	@$(FUZZ_CC) -fsanitize=fuzzer,address,undefined $^ -o $@ $(EXT_LIBS)
# Seeds: tests/fuzz/seeds/<name without fuzz_>/, and for the file parsers the shipped files.
fuzz_profile_yaml_SEEDS  := profiles/*.yaml
fuzz_walker_params_SEEDS := sim_plant/walker/params/*.yaml
fuzz_candecode_SEEDS     := tests/fuzz/seeds/candump/*
seeds_of = $($(1)_SEEDS) $(wildcard tests/fuzz/seeds/$(patsubst fuzz_%,%,$(1))/*)

# Run every fuzzer for SECONDS, starting from its seeds and its saved corpus.
fuzz-run: $(FUZZ_BINS)
	@for f in $(FUZZERS); do \
	  corpus=$(B)/fuzz/corpus/$$f; mkdir -p $$corpus; \
	  eval "seeds=\"$$(make -s --no-print-directory print-seeds-$$f)\""; \
	  cp $$seeds $$corpus/ 2>/dev/null || true; \
	  echo "fuzz: $$f for $(SECONDS) s"; \
	  dict=; [ -f tests/fuzz/$$f.dict ] && dict=-dict=tests/fuzz/$$f.dict; \
	  $(B)/fuzz/$$f -max_total_time=$(SECONDS) -max_len=70000 -print_final_stats=1 $$dict \
	    -artifact_prefix=$(B)/fuzz/ $$corpus >$(B)/fuzz/$$f.log 2>&1 \
	    || { tail -n 40 $(B)/fuzz/$$f.log; exit 1; }; \
	  grep -E 'stat::number_of_executed_units|Done' $(B)/fuzz/$$f.log | tr '\n' ' '; echo; \
	done
print-seeds-%:
	@echo $(call seeds_of,$*)

fuzz:
	@$(MAKE) --no-print-directory fuzz-run SECONDS=$(FUZZ_SECONDS)
fuzz-smoke:
	@$(MAKE) --no-print-directory fuzz-run SECONDS=$(FUZZ_SMOKE_SECONDS)

-include $(shell find $(B) -name '*.d' 2>/dev/null)
