# SPDX-License-Identifier: Apache-2.0
# One Makefile. Goals:
#   make            build the tools and the SIL runner into build/
#   make test       unit and integration tests (ASan + UBSan)
#   make check      everything CI runs: deps, format, static analysis, cross, test, fuzz smoke
#   make cross      control/ built freestanding for Cortex-M4F, purity proven
#   make bench      benchmarks (not part of check)
#   make fuzz       run the fuzzers for FUZZ_SECONDS each
#   make format     rewrite sources with clang-format

# Plain `make` builds the programs, whatever rule comes first below.
.DEFAULT_GOAL := all

B        := build
# `make` alone builds the tools (the first rule below would otherwise be a benchmark).
.DEFAULT_GOAL := all
CC       ?= cc
WARN     := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wformat=2 -Wvla -Wundef
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
CPPFLAGS := -I. -MMD -MP
OPT      := -O2 -g
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS_REL   = $(CSTD) $(WARN) $(OPT)
CFLAGS_TEST  = $(CSTD) $(WARN) -O1 -g $(SAN)
# control/ runs on a single-precision FPU: no silent double arithmetic there.
$(B)/rel/control/%.o $(B)/san/control/%.o: WARN += -Wdouble-promotion
LDLIBS   := -lm
FUZZ_SECONDS ?= 20

CONTROL_SRC := $(wildcard control/*.c)
REFDATA_SRC := sim_plant/refdata.c
PROFILE_IO_SRC := firmware/profile_yaml.c firmware/profile_bin.c firmware/file_read.c firmware/yaml_diag.c
SOURCES     := $(shell find control hal firmware sim_plant tools tests -name '*.[ch]' 2>/dev/null)

# ---- release objects and programs -----------------------------------------
$(B)/rel/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "CC      $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_REL) -c $< -o $@

# ---- test objects (sanitized) ----------------------------------------------
$(B)/san/%.o: %.c
	@mkdir -p $(dir $@)
	@echo "CC san  $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_TEST) -c $< -o $@

san_objs = $(patsubst %.c,$(B)/san/%.o,$(1))
rel_objs = $(patsubst %.c,$(B)/rel/%.o,$(1))

# Each test names exactly the sources it links.
TESTS := control/test_risefall control/test_pd control/test_gait control/test_safety \
         control/test_controller control/test_profile firmware/test_profile_yaml \
         firmware/test_spsc firmware/test_profile_mailbox firmware/test_fw firmware/test_fw_sensors \
         firmware/test_file_read firmware/test_profile_file \
         tools/test_table tools/test_profile_directions hal/test_motor_mit \
         hal/test_can_loopback hal/test_can_socketcan hal/test_motor_cia402 hal/test_candump hal/test_loadcell \
         sim_plant/test_sil sim_plant/test_muscle sim_plant/test_mbody \
         sim_plant/test_contact sim_plant/test_walker sim_plant/test_reflex sim_plant/test_walker_params sim_plant/test_walker_sil tools/test_cmaes \
         tools/test_candecode_json tools/test_output
test_risefall_SRC   := control/risefall.c
test_pd_SRC         := control/pd.c
test_gait_SRC       := control/gait.c
test_safety_SRC     := control/safety.c
test_profile_SRC    := control/profile.c control/risefall.c control/pd.c control/safety.c
test_controller_SRC := $(CONTROL_SRC)
test_profile_yaml_SRC := $(PROFILE_IO_SRC) $(CONTROL_SRC)
test_file_read_SRC := firmware/file_read.c
test_profile_file_SRC := firmware/profile_file.c $(PROFILE_IO_SRC) $(CONTROL_SRC)
test_profile_file_LIBS := -lyaml
test_profile_yaml_LIBS := -lyaml
test_fw_SRC := firmware/fw.c firmware/device.c hal/loadcell.c hal/motor_mit.c hal/motor.c hal/can.c \
               $(CONTROL_SRC)
test_fw_sensors_SRC := firmware/fw.c firmware/device.c hal/loadcell.c hal/can_loopback.c hal/can.c \
               hal/motor.c hal/motor_mit.c hal/motor_cia402.c $(CONTROL_SRC)
test_spsc_SRC := firmware/spsc.c
test_spsc_LIBS := -lpthread
test_profile_mailbox_SRC := firmware/profile_mailbox.c firmware/fw.c firmware/device.c hal/loadcell.c \
                            hal/can_loopback.c hal/motor_mit.c hal/motor.c hal/can.c $(CONTROL_SRC)
test_motor_mit_SRC := hal/motor_mit.c hal/motor.c hal/can.c
test_can_loopback_SRC := hal/can_loopback.c hal/can.c
test_can_socketcan_SRC := hal/can_socketcan.c hal/can.c
test_motor_cia402_SRC := hal/motor_cia402.c hal/motor.c hal/can.c
test_candump_SRC := hal/candump.c hal/can.c
test_loadcell_SRC := hal/loadcell.c hal/can.c
test_candecode_json_SRC = $(CANDECODE_SRC)
test_candecode_json_LIBS := -ljansson
test_output_SRC := tools/output.c tools/json_out.c
test_output_LIBS := -ljansson
test_sil_SRC = $(SIL_SRC)
test_sil_LIBS := -lyaml
test_sil_OBJS := $(B)/san/gen/refdata_bovi.o
test_walker_sil_SRC = $(SIL_SRC)
test_walker_sil_LIBS := -lyaml
test_walker_sil_OBJS := $(B)/san/gen/refdata_bovi.o
test_cmaes_SRC := tools/cmaes.c
test_muscle_SRC := sim_plant/muscle.c
test_mbody_SRC := sim_plant/mbody.c
test_contact_SRC := sim_plant/contact.c
test_reflex_SRC := sim_plant/reflex.c
test_walker_SRC := sim_plant/walker.c sim_plant/mbody.c sim_plant/muscle.c sim_plant/contact.c
test_walker_params_SRC := sim_plant/walker_params.c $(test_walker_SRC) sim_plant/reflex.c \
                          firmware/file_read.c firmware/file_replace.c firmware/yaml_diag.c
test_walker_params_LIBS := -lyaml
test_table_SRC :=
test_table_LIBS := -lyaml
test_profile_directions_SRC := tools/profile_metrics.c $(REFDATA_SRC) $(PROFILE_IO_SRC) $(CONTROL_SRC)
test_profile_directions_LIBS := -lyaml
test_profile_directions_OBJS := $(B)/san/gen/refdata_bovi.o

TEST_BINS := $(addprefix $(B)/tests/,$(TESTS))

define test_rule
$(B)/tests/$(1): $(call san_objs,tests/$(1).c $($(notdir $(1))_SRC)) $($(notdir $(1))_OBJS)
	@mkdir -p $$(dir $$@)
	@echo "LD san  $$@"
	@$$(CC) $$(CFLAGS_TEST) $$^ -o $$@ -lcmocka $$($(notdir $(1))_LIBS) $$(LDLIBS)
endef

BENCH_BINS := $(B)/bench/bench_control $(B)/bench/bench_codec
$(B)/bench/bench_codec: $(call rel_objs,tests/bench/bench_codec.c hal/motor_mit.c hal/motor.c hal/can.c)
	@mkdir -p $(dir $@)
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ $(LDLIBS)
$(B)/bench/bench_control: $(call rel_objs,tests/bench/bench_control.c $(CONTROL_SRC))
	@mkdir -p $(dir $@)
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ $(LDLIBS)

.PHONY: all sil test test-socketcan check cross bench fuzz fuzz-run fuzz-smoke format format-check lint deps-run deps-test clean run-tests
all: deps-run
	@$(MAKE) --no-print-directory $(TOOLS)

deps-run:
	@tools/deps.sh run
deps-test:
	@tools/deps.sh test

test: deps-test
	@$(MAKE) --no-print-directory run-tests

TOOLS := $(B)/ankle-profile $(B)/ankle-fit $(B)/ankle-walkopt $(B)/ankle-candecode $(B)/ankle-sil $(B)/ankle-fw \
         $(B)/ankle-mitemu
HAL_CODEC_SRC := hal/can.c hal/candump.c hal/motor.c hal/motor_mit.c hal/motor_cia402.c
FW_CORE_SRC := firmware/fw.c firmware/device.c hal/loadcell.c $(PROFILE_IO_SRC) $(CONTROL_SRC)
# The hardware build: no sim_plant/ in it.
FW_LINUX_SRC := $(wildcard firmware/linux/*.c) firmware/frame_log.c firmware/spsc.c firmware/profile_mailbox.c firmware/profile_file.c \
                hal/can_socketcan.c hal/can_unix.c $(HAL_CODEC_SRC) $(FW_CORE_SRC)
MITEMU_SRC := sim_plant/mitemu_main.c sim_plant/motor_emulator.c sim_plant/actuator.c hal/can_socketcan.c \
              hal/can_unix.c hal/loadcell.c $(HAL_CODEC_SRC)

$(B)/ankle-fw: $(call rel_objs,$(FW_LINUX_SRC))
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -lyaml -lpthread $(LDLIBS)

$(B)/ankle-mitemu: $(call rel_objs,$(MITEMU_SRC))
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ $(LDLIBS)
WALKER_SRC := sim_plant/walker.c sim_plant/mbody.c sim_plant/muscle.c sim_plant/reflex.c \
              sim_plant/walker_params.c sim_plant/patient.c sim_plant/walker_report.c \
              firmware/file_read.c firmware/file_replace.c firmware/yaml_diag.c
SIL_SRC := sim_plant/sil.c sim_plant/bench.c sim_plant/contact.c sim_plant/motor_emulator.c sim_plant/actuator.c \
           sim_plant/cia402_emulator.c \
           sim_plant/fault_driver.c hal/can_loopback.c $(HAL_CODEC_SRC) tools/svg.c tools/output.c tools/profile_metrics.c \
           $(FW_CORE_SRC) $(REFDATA_SRC) $(WALKER_SRC)

$(B)/ankle-sil: $(call rel_objs,sim_plant/sil_main.c tools/json_out.c $(SIL_SRC)) $(B)/rel/gen/refdata_bovi.o
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -lyaml -ljansson $(LDLIBS)

$(B)/ankle-walkopt: $(call rel_objs,tools/walker_opt.c tools/cmaes.c $(SIL_SRC)) $(B)/rel/gen/refdata_bovi.o
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -lyaml $(LDLIBS)

CANDECODE_SRC := tools/candecode.c tools/json_out.c tools/output.c $(HAL_CODEC_SRC)
$(B)/ankle-candecode: $(call rel_objs,tools/ankle_candecode.c $(CANDECODE_SRC))
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -ljansson $(LDLIBS)

# Static binaries for the SocketCAN VM (no sanitizers: they do not link statically).
VM_BINS := $(B)/vm/bin/vmtest $(B)/vm/bin/ankle-fw $(B)/vm/bin/ankle-mitemu
$(B)/vm/bin/ankle-fw: $(FW_LINUX_SRC)
	@mkdir -p $(dir $@)
	@echo "LD vm   $@"
	@$(CC) -I. $(CSTD) $(WARN) -O2 -static $^ -o $@ -lyaml -lpthread -lm
$(B)/vm/bin/ankle-mitemu: $(MITEMU_SRC)
	@mkdir -p $(dir $@)
	@echo "LD vm   $@"
	@$(CC) -I. $(CSTD) $(WARN) -O2 -static $^ -o $@ -lm
$(B)/vm/bin/vmtest: tests/vm/vmtest.c hal/can_socketcan.c hal/can.c hal/motor_mit.c hal/motor.c sim_plant/motor_emulator.c sim_plant/actuator.c
	@mkdir -p $(dir $@)
	@echo "LD vm   $@"
	@$(CC) -I. $(CSTD) $(WARN) -O2 -static $^ -o $@ -lm

TEST_SCRIPTS := tests/purity_test.sh tests/tools/test_ankle_profile.sh tests/tools/test_candecode.sh tests/tools/test_walkopt.sh \
                tests/sim_plant/test_ankle_sil.sh tests/firmware/test_ankle_fw.sh \
                tests/vm/test_socketcan.sh \
                tests/vm/test_vm_harness.sh

# Test helpers that are not test programs themselves.
$(B)/tests/firmware/slow_open.so: tests/firmware/slow_open.c
	@mkdir -p $(dir $@)
	@echo "LD so   $@"
	@$(CC) -shared -fPIC -O1 $(WARN) $< -o $@ -ldl
TEST_HELPERS := $(B)/tests/firmware/slow_open.so

run-tests: $(TEST_BINS) $(TOOLS) $(VM_BINS) $(TEST_HELPERS)
	@tools/run-tests.sh $(TEST_BINS) -- $(TEST_SCRIPTS)

test-socketcan: deps-test $(VM_BINS)
	@tests/vm/test_socketcan.sh

cross:
	@tools/check-purity.sh control $(B)/cross

# The main job: the SIL demo, default profile, against the built-in plant.
SIL_ARGS ?= --plant walker --profile profiles/pow.yaml --duration 30 --out $(B)/sil
sil: deps-run
	@$(MAKE) --no-print-directory $(B)/ankle-sil
	@$(B)/ankle-sil $(SIL_ARGS)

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
	@$(MAKE) --no-print-directory format-check lint cross fuzz-smoke run-tests

bench: $(BENCH_BINS) $(B)/ankle-sil $(B)/ankle-fw $(B)/ankle-mitemu
	@tools/deps.sh bench
	@for b in $(BENCH_BINS); do $$b || exit 1; done
	@tests/bench/bench_m4.sh
	@tests/bench/bench_sil.sh
	@tests/bench/bench_walker.sh
	@tests/bench/bench_fw_loop.sh

clean:
	rm -rf $(B)

# Test rules last: their prerequisites use every source list above.
$(foreach t,$(TESTS),$(eval $(call test_rule,$(t))))

-include $(shell find $(B) -name '*.d' 2>/dev/null)

# ---- generated data, tools ---------------------------------------------------
$(B)/gen/refdata_bovi.c: sim_plant/data/bovi2011_adult_natural.csv tools/csv2c.awk
	@mkdir -p $(dir $@)
	@awk -f tools/csv2c.awk $< >$@.tmp && mv $@.tmp $@

$(B)/rel/gen/%.o: $(B)/gen/%.c
	@mkdir -p $(dir $@)
	@echo "CC      $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_REL) -c $< -o $@
$(B)/san/gen/%.o: $(B)/gen/%.c
	@mkdir -p $(dir $@)
	@echo "CC san  $<"
	@$(CC) $(CPPFLAGS) $(CFLAGS_TEST) -c $< -o $@

REFDATA_REL := $(call rel_objs,$(REFDATA_SRC)) $(B)/rel/gen/refdata_bovi.o
REFDATA_SAN := $(call san_objs,$(REFDATA_SRC)) $(B)/san/gen/refdata_bovi.o

$(B)/ankle-fit: $(call rel_objs,tools/fit_profiles.c tools/profile_metrics.c firmware/file_replace.c \
                  $(PROFILE_IO_SRC) $(CONTROL_SRC)) $(REFDATA_REL)
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -lyaml $(LDLIBS)

.PHONY: profiles
profiles: $(B)/ankle-fit
	$(B)/ankle-fit profiles

$(B)/ankle-profile: $(call rel_objs,tools/ankle_profile.c tools/profile_metrics.c tools/svg.c firmware/device.c \
                      firmware/file_replace.c $(PROFILE_IO_SRC) $(CONTROL_SRC)) $(REFDATA_REL)
	@echo "LD      $@"
	@$(CC) $(CFLAGS_REL) $^ -o $@ -lyaml $(LDLIBS)

# ---- fuzzing (clang libFuzzer + ASan + UBSan) ---------------------------------
FUZZ_CC      := clang
FUZZ_CFLAGS   = $(CSTD) -I. -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_SMOKE_SECONDS ?= 8
FUZZERS := fuzz_profile_yaml fuzz_walker_params fuzz_mit fuzz_cia402 fuzz_candump fuzz_candecode \
           fuzz_loadcell
fuzz_profile_yaml_SRC := $(PROFILE_IO_SRC) $(CONTROL_SRC)
fuzz_profile_yaml_LIBS := -lyaml
fuzz_profile_yaml_SEEDS := profiles/*.yaml tests/fuzz/seeds/profile_yaml/*
fuzz_walker_params_SRC := sim_plant/walker_params.c firmware/file_read.c firmware/file_replace.c \
                          firmware/yaml_diag.c
fuzz_walker_params_LIBS := -lyaml
fuzz_walker_params_SEEDS := sim_plant/params/*.yaml tests/fuzz/seeds/walker_params/*
fuzz_mit_SRC := hal/motor_mit.c hal/motor.c hal/can.c
fuzz_mit_SEEDS := tests/fuzz/seeds/mit/*
fuzz_cia402_SRC := hal/motor_cia402.c hal/motor.c hal/can.c
fuzz_cia402_SEEDS := tests/fuzz/seeds/cia402/*
fuzz_candump_SRC := hal/candump.c hal/can.c
fuzz_candump_SEEDS := tests/fuzz/seeds/candump/*
fuzz_loadcell_SRC := hal/loadcell.c hal/can.c
fuzz_loadcell_SEEDS := tests/fuzz/seeds/loadcell/*
fuzz_candecode_SRC = $(CANDECODE_SRC)
fuzz_candecode_LIBS := -ljansson
fuzz_candecode_SEEDS := tests/fuzz/seeds/candump/*

define fuzz_rule
$(B)/fuzz/$(1): tests/fuzz/$(1).c $($(1)_SRC)
	@mkdir -p $$(dir $$@)
	@echo "FUZZ LD $$@"
	@$$(FUZZ_CC) $$(FUZZ_CFLAGS) $$^ -o $$@ $$($(1)_LIBS) -lm
endef
$(foreach f,$(FUZZERS),$(eval $(call fuzz_rule,$(f))))

FUZZ_BINS := $(addprefix $(B)/fuzz/,$(FUZZERS))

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
	@echo $($*_SEEDS)

fuzz:
	@$(MAKE) --no-print-directory fuzz-run SECONDS=$(FUZZ_SECONDS)
fuzz-smoke:
	@$(MAKE) --no-print-directory fuzz-run SECONDS=$(FUZZ_SMOKE_SECONDS)
