# One doctest executable per CTest label; the default test command runs every label but `slow`.
include(doctest)

add_library(tdgr_doctest_main STATIC doctest_main.cpp)
target_link_libraries(tdgr_doctest_main PUBLIC doctest::doctest)

# CTest splits test names at ';' (doctest_discover_tests passes a list), and a doctest filter that
# matches nothing passes: a TEST_CASE name with ';' would silently run nothing. Refuse them.
add_test(NAME meta/no-semicolon-in-test-names
         COMMAND bash -c "! grep -rnE 'TEST_CASE\\(\"[^\"]*;' '${CMAKE_CURRENT_SOURCE_DIR}'")
set_tests_properties(meta/no-semicolon-in-test-names PROPERTIES LABELS unit)

# The runtime core (every configuration, cross builds included): labels core and heapfree.
add_subdirectory(core)
add_subdirectory(heapfree)
if(TDGR_CORE_ONLY)
  return()
endif()
if(NOT TDGR_BUILD_TRAINER)
  # The runtime without the trainer (the aarch64-runtime cross build, on the target's MuJoCo): the
  # runtime's tests that need no trainer, and the experts through tdgr-run.
  file(GLOB TDGR_RUNTIME_ONLY_TESTS CONFIGURE_DEPENDS runtime/test_task_*.cpp)
  add_executable(tdgr_runtime_tests runtime/test_registry.cpp runtime/test_rng.cpp runtime/test_hand_dynamics.cpp
                                    runtime/test_hand_tracking.cpp
                                    ${TDGR_RUNTIME_ONLY_TESTS})
  target_link_libraries(tdgr_runtime_tests PRIVATE tdgr_doctest_main tdgr_runtime tdgr_options)
  target_include_directories(tdgr_runtime_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  doctest_discover_tests(tdgr_runtime_tests TEST_PREFIX "runtime/" PROPERTIES LABELS unit
                         ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
  add_test(NAME runtime/tdgr-run-experts COMMAND tdgr-run --tasks cw10 --episodes 3)
  set_tests_properties(runtime/tdgr-run-experts PROPERTIES LABELS unit ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
  return()
endif()

function(tdgr_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tdgr_doctest_main tdgr_trainer tdgr_runtime tdgr_options)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE TDGR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  doctest_discover_tests(${name} TEST_PREFIX "${label}/" PROPERTIES LABELS ${label}
                         ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
endfunction()

file(GLOB TDGR_UNIT_TESTS CONFIGURE_DEPENDS runtime/test_*.cpp trainer/test_*.cpp)
tdgr_test_executable(tdgr_unit_tests unit ${TDGR_UNIT_TESTS})

# Memory-bound tests replace the global operator new, so they live in an executable of their own.
file(GLOB TDGR_MEMORY_TESTS CONFIGURE_DEPENDS memory/*.cpp)
tdgr_test_executable(tdgr_memory_tests memory ${TDGR_MEMORY_TESTS})
target_compile_definitions(tdgr_unit_tests PRIVATE TDGR_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/runtime/fuzz_corpus"
                           TDGR_TRAINER_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/trainer/fuzz_corpus")

# The loaders' libFuzzer targets: an opt-in clang build of its own (scripts/fuzz.sh).
option(TDGR_FUZZ "Build the libFuzzer target of the model loaders (clang; CMAKE_CXX_FLAGS with fuzzer-no-link)" OFF)
if(TDGR_FUZZ)
  add_executable(tdgr_fuzz_loader runtime/fuzz_loader.cpp)
  target_include_directories(tdgr_fuzz_loader PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(tdgr_fuzz_loader PRIVATE tdgr_runtime tdgr_options)
  target_link_options(tdgr_fuzz_loader PRIVATE -fsanitize=fuzzer,address,undefined)
  foreach(kind dataset checkpoint config)  # the trainer's loaders, one target a file kind
    add_executable(tdgr_fuzz_${kind} trainer/fuzz_trainer.cpp)
    target_include_directories(tdgr_fuzz_${kind} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_definitions(tdgr_fuzz_${kind} PRIVATE TDGR_FUZZ_KIND=${kind})
    target_link_libraries(tdgr_fuzz_${kind} PRIVATE tdgr_trainer tdgr_options)
    target_link_options(tdgr_fuzz_${kind} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

file(GLOB TDGR_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/*.cpp)
tdgr_test_executable(tdgr_integration_tests integration ${TDGR_INTEGRATION_TESTS})
target_compile_definitions(tdgr_integration_tests PRIVATE TDGR_RUN_BIN="$<TARGET_FILE:tdgr-run>")
add_dependencies(tdgr_integration_tests tdgr-run)

file(GLOB TDGR_SLOW_TESTS CONFIGURE_DEPENDS slow/*.cpp)
tdgr_test_executable(tdgr_slow_tests slow ${TDGR_SLOW_TESTS})

# Command-line errors: one clear line and a non-zero exit, never a crash.
set(TDGR_EXPECT "${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.sh")
set(TDGR_CLI_TMP "${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${TDGR_CLI_TMP}")
file(WRITE "${TDGR_CLI_TMP}/not-a-dataset.tdgrd" "this is not a FlatBuffer, just text long enough to pass size checks")
function(tdgr_cli_error_test name regex)
  add_test(NAME cli/${name} COMMAND bash "${TDGR_EXPECT}" "${regex}" ${ARGN})
  set_tests_properties(cli/${name} PROPERTIES LABELS integration ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
endfunction()
tdgr_cli_error_test(tdgr-unknown-subcommand "unknown subcommand 'frobnicate'" $<TARGET_FILE:tdgr> frobnicate)
tdgr_cli_error_test(tdgr-unknown-flag "unknown flag '--frobnicate'" $<TARGET_FILE:tdgr> --frobnicate)
tdgr_cli_error_test(tdgr-collect-unknown-flag "not expected: --bogus" $<TARGET_FILE:tdgr> collect --out x --bogus)
tdgr_cli_error_test(tdgr-collect-unknown-task "unknown task 'pish'" $<TARGET_FILE:tdgr> collect --tasks pish
                    --out "${TDGR_CLI_TMP}/never-written.tdgrd")
tdgr_cli_error_test(tdgr-data-info-missing "missing.tdgrd: cannot open" $<TARGET_FILE:tdgr> data-info
                    "${TDGR_CLI_TMP}/missing.tdgrd")
tdgr_cli_error_test(tdgr-data-info-foreign "not-a-dataset.tdgrd: not a tdgr dataset" $<TARGET_FILE:tdgr> data-info
                    "${TDGR_CLI_TMP}/not-a-dataset.tdgrd")
tdgr_cli_error_test(tdgr-run-unknown-task "unknown task 'pussh'" $<TARGET_FILE:tdgr-run> --task pussh)
tdgr_cli_error_test(tdgr-run-unknown-flag "not expected: --bogus" $<TARGET_FILE:tdgr-run> --task push --bogus)
# A 3 GiB sparse file is refused from its first 12 bytes, in well under the test's timeout (it used to
# be read whole: 3 GiB of memory and 270 s before "not a tdgr policy").
add_test(NAME cli/tdgr-run-huge-file
         COMMAND bash -c "truncate -s 3G '${TDGR_CLI_TMP}/huge.tdgrp' && bash '${TDGR_EXPECT}' 'huge.tdgrp: not a tdgr policy or generator' \
                 '$<TARGET_FILE:tdgr-run>' inspect '${TDGR_CLI_TMP}/huge.tdgrp'; rc=$?; rm -f '${TDGR_CLI_TMP}/huge.tdgrp'; exit $rc")
set_tests_properties(cli/tdgr-run-huge-file PROPERTIES LABELS integration TIMEOUT 20)
tdgr_cli_error_test(tdgr-run-bad-episodes "--episodes" $<TARGET_FILE:tdgr-run> --task push --episodes -3)
# tdgr-run embed: a policy as C source for flash (tdgr/model_source.hpp); inspect --json for tools.
set(TDGR_FIXTURE_POLICY "${PROJECT_SOURCE_DIR}/tests/core/fixtures/policy.tdgrp")
tdgr_cli_error_test(tdgr-run-embed-bad-name "name '9x': expected a C identifier" $<TARGET_FILE:tdgr-run> embed
                    "${TDGR_FIXTURE_POLICY}" --name 9x --out "${TDGR_CLI_TMP}")
tdgr_cli_error_test(tdgr-run-embed-foreign "not-a-dataset.tdgrd: not a tdgr policy" $<TARGET_FILE:tdgr-run> embed
                    "${TDGR_CLI_TMP}/not-a-dataset.tdgrd" --out "${TDGR_CLI_TMP}")
tdgr_cli_error_test(tdgr-run-embed-no-dir "no-such-dir/p.h.tmp: cannot write" $<TARGET_FILE:tdgr-run> embed
                    "${TDGR_FIXTURE_POLICY}" --name p --out "${TDGR_CLI_TMP}/no-such-dir")
# The generated pair compiles as C11 with every warning, and as C++ (a C++ firmware compiles it as such).
add_test(NAME cli/tdgr-run-embed-compiles
         COMMAND bash -c "set -e; '$<TARGET_FILE:tdgr-run>' embed '${TDGR_FIXTURE_POLICY}' --name fixture_policy --out '${TDGR_CLI_TMP}'
                          cc -std=c11 -Wall -Wextra -Wpedantic -Werror -c '${TDGR_CLI_TMP}/fixture_policy.c' -o '${TDGR_CLI_TMP}/fixture_policy_c.o'
                          c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -x c++ -c '${TDGR_CLI_TMP}/fixture_policy.c' -o '${TDGR_CLI_TMP}/fixture_policy_cpp.o'
                          nm '${TDGR_CLI_TMP}/fixture_policy_c.o' | grep -q ' R fixture_policy_words'
                          nm '${TDGR_CLI_TMP}/fixture_policy_cpp.o' | grep -q ' R fixture_policy_words'")
add_test(NAME cli/tdgr-run-inspect-json COMMAND tdgr-run inspect --json "${TDGR_FIXTURE_POLICY}")
# data-info --compare: the phase table of a small real dataset (one trajectory of push)
add_test(NAME cli/tdgr-data-info-compare
         COMMAND bash -c "set -e; '$<TARGET_FILE:tdgr>' collect --tasks push --per-task 1 --out '${TDGR_CLI_TMP}/one-push.tdgrd' >/dev/null
                          '$<TARGET_FILE:tdgr>' data-info '${TDGR_CLI_TMP}/one-push.tdgrd' --compare")
set_tests_properties(cli/tdgr-data-info-compare PROPERTIES LABELS integration
  ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}" PASS_REGULAR_EXPRESSION
  "task +demos \\|  length   t-DGR +vs original +vs \\|   phase   orig\\. +vs \\|   grip  orig\\. +vs\n  push +1 \\| +[0-9.]+ +63\\.1 ")
# --realtime's start-up report and the platform probe beside the latency table (one paced episode of push)
add_test(NAME cli/tdgr-run-realtime-report COMMAND tdgr-run --model "${TDGR_FIXTURE_POLICY}" --task push
         --episodes 1 --max-steps 8 --realtime --warmup-episodes 0 --allow-faults)
set_tests_properties(cli/tdgr-run-realtime-report PROPERTIES LABELS integration
  ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}" PASS_REGULAR_EXPRESSION
  "realtime start-up:\n  pinned: CPU [0-9]+\n  memory locked: .*\n  stack pre-faulted: 256 KiB touched\n.*the platform's own jitter at [0-9]+ us")
set_tests_properties(cli/tdgr-run-embed-compiles cli/tdgr-run-inspect-json PROPERTIES LABELS integration)
set_tests_properties(cli/tdgr-run-inspect-json PROPERTIES PASS_REGULAR_EXPRESSION
  "^\\{\"kind\": \"policy\".*\"reset_obs\": \"fresh\", \"tasks\".*\"inference\": \\{\"model_bytes\": 31232, \"model_alignment\": 8, \"arena_bytes\": 784, \"arena_alignment\": 64")
file(WRITE "${TDGR_CLI_TMP}/empty.tdgrd" "")
tdgr_cli_error_test(tdgr-train-unknown-method "unknown method 'fintune'" $<TARGET_FILE:tdgr> train --method fintune
                    --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-preset "unknown preset 'fast'" $<TARGET_FILE:tdgr> train --preset fast
                    --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-batch-size "--batch-size: expected a positive number, found 0" $<TARGET_FILE:tdgr> train
                    --batch-size 0 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-missing-data "missing.tdgrd: cannot open" $<TARGET_FILE:tdgr> train --preset smoke
                    --data "${TDGR_CLI_TMP}/missing.tdgrd" --out "${TDGR_CLI_TMP}/run-missing-data")
tdgr_cli_error_test(tdgr-train-empty-data "empty.tdgrd: not a tdgr dataset" $<TARGET_FILE:tdgr> train --preset smoke
                    --data "${TDGR_CLI_TMP}/empty.tdgrd" --out "${TDGR_CLI_TMP}/run-empty-data")
tdgr_cli_error_test(tdgr-train-negative-seed "--seed: expected a non-negative integer, found '-1'" $<TARGET_FILE:tdgr>
                    train --seed -1 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-bad-threads "--threads: Value x not in range" $<TARGET_FILE:tdgr> train --threads x
                    --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-negative-first-stage-epochs "--first-stage-epochs: expected 0 \\(the same as --epochs\\) or more, found -2"
                    $<TARGET_FILE:tdgr> train --preset smoke --first-stage-epochs -2 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-no-out "--out DIR is required" $<TARGET_FILE:tdgr> train)
tdgr_cli_error_test(tdgr-train-resume-nothing "no checkpoint to resume from" $<TARGET_FILE:tdgr> train --resume
                    --out "${TDGR_CLI_TMP}/nothing-here")
tdgr_cli_error_test(tdgr-toy-no-out "toy: --out DIR is required" $<TARGET_FILE:tdgr> toy)
tdgr_cli_error_test(tdgr-toy-bad-threads "--threads: Value 0 not in range" $<TARGET_FILE:tdgr> toy --threads 0
                    --out "${TDGR_CLI_TMP}/never-toy")
tdgr_cli_error_test(tdgr-toy-out-under-file "not-a-dataset.tdgrd/toy: cannot create directory" $<TARGET_FILE:tdgr>
                    toy --out "${TDGR_CLI_TMP}/not-a-dataset.tdgrd/toy")
file(MAKE_DIRECTORY "${TDGR_CLI_TMP}/toy-blocked/toy.svg")
tdgr_cli_error_test(tdgr-toy-output-is-directory "toy.svg: is a directory" $<TARGET_FILE:tdgr> toy
                    --out "${TDGR_CLI_TMP}/toy-blocked")
tdgr_cli_error_test(tdgr-train-replay-ratio "--replay-ratio: expected a number in \\(0, 1\\)" $<TARGET_FILE:tdgr>
                    train --method tdgr --replay-ratio 1.5 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-sampler "unknown sampler 'ddjm'" $<TARGET_FILE:tdgr> train --method tdgr
                    --sampler ddjm --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-ddim-steps "--ddim-steps: expected at most --diffusion-steps" $<TARGET_FILE:tdgr>
                    train --method tdgr --ddim-steps 2000 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-unet "unknown layout 'huge'" $<TARGET_FILE:tdgr> train --method dgr
                    --unet huge --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-ewc-gamma "--ewc-gamma: expected a number in \\[0, 1\\]" $<TARGET_FILE:tdgr> train
                    --method oewc --ewc-gamma 2 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-packnet-prune "--packnet-prune: expected a share in \\[0, 1\\), found 1.5" $<TARGET_FILE:tdgr>
                    train --method packnet --packnet-prune 1.5 --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-gan-finetune "--generator gan: only for a method with a generator \\(tdgr, dgr, cril\\); finetune has none"
                    $<TARGET_FILE:tdgr> train --generator gan --method finetune --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-gan-oracle "--replay oracle: with --generator diffusion only" $<TARGET_FILE:tdgr> train
                    --method tdgr --generator gan --replay oracle --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-generator "--generator: unknown generator 'vae'; valid: diffusion, gan"
                    $<TARGET_FILE:tdgr> train --method dgr --generator vae --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-renamed-unet "the layout 'default' is now called 'quarter'" $<TARGET_FILE:tdgr> train
                    --method dgr --unet default --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-window-norm "--window-norm: unknown normalisation 'channel'" $<TARGET_FILE:tdgr>
                    train --method tdgr --window-norm channel --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-replay "--replay: unknown replay source 'real'" $<TARGET_FILE:tdgr>
                    train --method tdgr --replay real --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-oracle-finetune "--replay oracle: only for --method tdgr or dgr" $<TARGET_FILE:tdgr>
                    train --method finetune --replay oracle --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-train-unknown-prediction "unknown target 'noise'" $<TARGET_FILE:tdgr>
                    train --method tdgr --prediction noise --out "${TDGR_CLI_TMP}/never")
tdgr_cli_error_test(tdgr-fidelity-no-run "fidelity: --run DIR is required" $<TARGET_FILE:tdgr> fidelity)
tdgr_cli_error_test(tdgr-fidelity-missing-run "nowhere: no checkpoints to measure" $<TARGET_FILE:tdgr> fidelity
                    --run "${TDGR_CLI_TMP}/nowhere")
tdgr_cli_error_test(tdgr-ablate-unknown-study "unknown study 'bogus'" $<TARGET_FILE:tdgr> ablate bogus
                    --out "${TDGR_CLI_TMP}/never-ablate")
tdgr_cli_error_test(tdgr-ablate-bad-sampler "--samplers: unknown sampler 'dpm'" $<TARGET_FILE:tdgr> ablate sampler
                    --samplers dpm --data "${TDGR_CLI_TMP}/missing.tdgrd" --out "${TDGR_CLI_TMP}/never-ablate")
# The two CLI smokes train in child processes (tdgr sweep, and tdgr ablate on top of it): label
# subprocess-training, left out of the sanitizer preset, where each child's training takes 15 times as long
# (10 minutes of the CI's 30 for code the in-process integration tests already run under the sanitizers).
add_test(NAME cli/tdgr-sweep-smoke COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_smoke.sh"
                                     $<TARGET_FILE:tdgr> "${TDGR_CLI_TMP}")
set_tests_properties(cli/tdgr-sweep-smoke PROPERTIES LABELS "integration;subprocess-training"
                     ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")
add_test(NAME cli/tdgr-ablate-smoke COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/ablate_smoke.sh"
                                      $<TARGET_FILE:tdgr> "${TDGR_CLI_TMP}")
set_tests_properties(cli/tdgr-ablate-smoke PROPERTIES LABELS "integration;subprocess-training"
                     ENVIRONMENT "TDGR_MODELS_DIR=${TDGR_MODELS_DIR}")

# Exported models: tdgr export and tdgr-run --model / inspect.
file(WRITE "${TDGR_CLI_TMP}/empty.tdgrp" "")
file(MAKE_DIRECTORY "${TDGR_CLI_TMP}/a-directory.tdgrp")
tdgr_cli_error_test(tdgr-export-no-run "export: --run DIR is required" $<TARGET_FILE:tdgr> export)
tdgr_cli_error_test(tdgr-export-missing-run "nowhere: not a run directory" $<TARGET_FILE:tdgr> export
                    --run "${TDGR_CLI_TMP}/nowhere")
tdgr_cli_error_test(tdgr-export-bad-stage "--stage: Value 0 not in range" $<TARGET_FILE:tdgr> export --run x --stage 0)
tdgr_cli_error_test(tdgr-run-model-missing "missing.tdgrp: cannot open" $<TARGET_FILE:tdgr-run> --task push
                    --model "${TDGR_CLI_TMP}/missing.tdgrp")
tdgr_cli_error_test(tdgr-run-model-directory "a-directory.tdgrp: is a directory" $<TARGET_FILE:tdgr-run> --task push
                    --model "${TDGR_CLI_TMP}/a-directory.tdgrp")
tdgr_cli_error_test(tdgr-run-model-empty "empty.tdgrp: empty file" $<TARGET_FILE:tdgr-run> --task push
                    --model "${TDGR_CLI_TMP}/empty.tdgrp")
tdgr_cli_error_test(tdgr-run-model-foreign "not-a-dataset.tdgrd: not a tdgr policy \\(expected file identifier 'TDGP'\\)"
                    $<TARGET_FILE:tdgr-run> --task push --model "${TDGR_CLI_TMP}/not-a-dataset.tdgrd")
tdgr_cli_error_test(tdgr-run-policy-needs-model "--controller policy needs --model" $<TARGET_FILE:tdgr-run> --task push
                    --controller policy)
tdgr_cli_error_test(tdgr-run-inspect-missing "missing.tdgrp: cannot open" $<TARGET_FILE:tdgr-run> inspect
                    "${TDGR_CLI_TMP}/missing.tdgrp")
tdgr_cli_error_test(tdgr-run-inspect-foreign "not a tdgr policy" $<TARGET_FILE:tdgr-run> inspect
                    "${TDGR_CLI_TMP}/not-a-dataset.tdgrd")
