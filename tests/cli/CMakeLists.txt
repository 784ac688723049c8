# The belay command line on good and bad problem configs: exit codes and messages
# that name the file, line and key.
function(belay_cli_test name expect)
  cmake_parse_arguments(ARG "" "" "ARGS;MATCH" ${ARGN})
  add_test(NAME cli:${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:belay> "-DARGS=${ARG_ARGS}" -DEXPECT=${expect}
            "-DREGEX=${ARG_MATCH}" -DWORKDIR=${CMAKE_CURRENT_SOURCE_DIR}/data
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli:${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR}")
endfunction()

belay_cli_test(check-ok 0 ARGS check good.yaml MATCH "variables +104" "continuity +80")
belay_cli_test(plugins 0 ARGS plugins --brief MATCH "cart_pole" "multiple_shooting" "rk4")
belay_cli_test(unknown-plugin 2 ARGS check bad_unknown_plugin.yaml
  MATCH "bad_unknown_plugin.yaml:3" "model.plugin" "cart_pol" "cart_pole")
belay_cli_test(yaml-syntax 2 ARGS check bad_syntax.yaml MATCH "bad_syntax.yaml:[45]:" "YAML syntax error")
belay_cli_test(unknown-key 2 ARGS check bad_unknown_key.yaml MATCH "bad_unknown_key.yaml:4" "horizon.intervalz")
belay_cli_test(vector-size 2 ARGS check bad_vector_size.yaml MATCH "bad_vector_size.yaml:9" "guess.states.from" "4 states")
belay_cli_test(min-max 2 ARGS check bad_min_max.yaml MATCH "bad_min_max.yaml:6" "states.q1")
belay_cli_test(node-range 2 ARGS check bad_node_range.yaml MATCH "bad_node_range.yaml" "terms\\[0\\]" "outside the horizon")
belay_cli_test(unknown-variable 2 ARGS check bad_unknown_variable.yaml
  MATCH "bad_unknown_variable.yaml:7" "terms\\[0\\].options" "speed")
belay_cli_test(override 2 ARGS check good.yaml --set horizon.intervals=0 MATCH "--set horizon.intervals=0" "horizon.intervals")
belay_cli_test(missing-file 2 ARGS check no_such_file.yaml MATCH "no_such_file.yaml")
# Formula models (models/formula): each mistake at its file, line (and column in the file) and key.
belay_cli_test(formula-ok 0 ARGS check ${PROJECT_SOURCE_DIR}/examples/formula/cart_pole.yaml
  MATCH "variables +504" "continuity +400")
belay_cli_test(formula-unknown-symbol 2 ARGS check bad_formula_symbol.yaml
  MATCH "bad_formula_symbol.yaml:9:19: model.options.dynamics.dq" "unknown symbol 'ddq' at column 9"
        "known: q, dq, u")
belay_cli_test(formula-arity 2 ARGS check bad_formula_arity.yaml
  MATCH "bad_formula_arity.yaml:9:15: model.options.dynamics.dq" "'atan2' takes 2 arguments, got 1")
# A formula model's definitions are quantities that terms read by name (here the drag).
belay_cli_test(formula-quantity 0 ARGS check ${PROJECT_SOURCE_DIR}/examples/formula/goddard.yaml
  "--set" "terms.drag_cap={plugin: expression, options: {constraint: 'drag <= 0.1'}}"
  MATCH "expression +101 rows +1 cost terms")
belay_cli_test(formula-no-rhs 2 ARGS check bad_formula_no_rhs.yaml
  MATCH "bad_formula_no_rhs.yaml:8:" "model.options.dynamics" "state 'dq' has no right-hand side")

# Phased problems (core/run/phases): sizes per phase and of the linkage; bad linkage and times.
belay_cli_test(phases-check 0 ARGS check ${PROJECT_SOURCE_DIR}/examples/phases/two_stage.yaml
  MATCH "first_stage +124 variables +94 rows" "second_stage +244 variables +181 rows"
        "linkage +3 rows" "first_stage>second_stage.jump +1 rows"
        "stages +none: a phased problem publishes no stage structure")
belay_cli_test(phases-unknown-state 2 ARGS check bad_phases_state.yaml
  MATCH "bad_phases_state.yaml:15:" "linkage\\[0\\].continuity" "'speed' is not a state of phase 'a'")
belay_cli_test(phases-jump-state 2 ARGS check bad_phases_jump.yaml
  MATCH "bad_phases_jump.yaml:16:" "linkage\\[0\\].jump.mass" "'mass' is not a state of phase 'b'")
belay_cli_test(phases-chain 2 ARGS check bad_phases_chain.yaml
  MATCH "bad_phases_chain.yaml:9:" "phases\\[1\\].start" "the phases' times cannot chain"
        "phase 'a' lasts T = 0.5")
belay_cli_test(phases-key 2 ARGS check bad_phases_key.yaml
  MATCH "bad_phases_key.yaml:10:" "phases\\[1\\].horizon.intervalz")
# A phased solve, then its replay from result.json (every row, the mass jump at the linkage too).
if(TARGET belay_plugin_ipopt)
  belay_cli_test(phases-solve 0 ARGS solve ${PROJECT_SOURCE_DIR}/examples/phases/two_stage.yaml
    -o ${CMAKE_CURRENT_BINARY_DIR}/phases/two_stage --set solver.options.print_level=0
    MATCH "Solve_Succeeded" "objective -1.0145")
  set_tests_properties(cli:phases-solve PROPERTIES FIXTURES_SETUP phases_result)
  belay_cli_test(phases-replay 0 ARGS replay ${CMAKE_CURRENT_BINARY_DIR}/phases/two_stage/result.json
    MATCH "first_stage>second_stage.jump +1 " "second_stage.trapezoidal_defect" "every constraint holds")
  set_tests_properties(cli:phases-replay PROPERTIES FIXTURES_REQUIRED phases_result)
endif()

# belay plot: bad input exits 2 naming the file, a failing plotter exits 1 (no Python needed);
# then plot_test.py draws real and synthetic results (skipped if matplotlib is missing).
belay_cli_test(plot-missing-file 2 ARGS plot no_such_result.json MATCH "no_such_result.json: cannot open")
belay_cli_test(plot-not-json 2 ARGS plot plot_not_json.json MATCH "plot_not_json.json: not JSON")
belay_cli_test(plot-no-format 2 ARGS plot plot_no_format.json MATCH "plot_no_format.json: not a belay result")
belay_cli_test(plot-bad-format 2 ARGS plot plot_minimal.json --format jpg MATCH "--format" "jpg")
belay_cli_test(plot-python-fails 1 ARGS plot plot_minimal.json -o ${CMAKE_CURRENT_BINARY_DIR}/plot/fails
  MATCH "the plotter failed")
set_property(TEST cli:plot-python-fails APPEND PROPERTY ENVIRONMENT "BELAY_PYTHON=/bin/false")
belay_cli_test(plot-no-script 1 ARGS plot plot_minimal.json -o ${CMAKE_CURRENT_BINARY_DIR}/plot/fails
  MATCH "belay_plot.py was not found" "no_such_plot.py")
set_property(TEST cli:plot-no-script APPEND PROPERTY ENVIRONMENT "BELAY_PLOT_SCRIPT=/no/such_dir/no_such_plot.py")
if(EXISTS /usr/bin/python3)
  foreach(case solve rope gap phases)
    add_test(NAME cli:plot-${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py --belay $<TARGET_FILE:belay>
              --script ${PROJECT_SOURCE_DIR}/apps/belay/plot/belay_plot.py
              --data ${CMAKE_CURRENT_SOURCE_DIR}/data --work ${CMAKE_CURRENT_BINARY_DIR}/plot ${case})
    set_tests_properties(cli:plot-${case} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
      ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR}")
  endforeach()
endif()

# The flagship: scripts/run-rappelling solves the four scenarios (the gap in its two stages),
# replays and plots them, then check_rappelling.py checks what the paper reports and the paper
# formulation's rows on each result. About 3 minutes on 2 cores; not in the sanitizer build
# (Debug, -O1), where it would take far longer.
if(EXISTS /usr/bin/python3 AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_test(NAME rappelling:four-scenarios
    COMMAND /bin/bash -c "\"$0\" --out \"$1\" && /usr/bin/python3 \"$2\" \"$3\" \"$1\" \"$4\""
            ${PROJECT_SOURCE_DIR}/scripts/run-rappelling ${CMAKE_CURRENT_BINARY_DIR}/rappelling
            ${CMAKE_CURRENT_SOURCE_DIR}/check_rappelling.py $<TARGET_FILE:belay>
            ${PROJECT_SOURCE_DIR}/examples/rappelling)
  set_tests_properties(rappelling:four-scenarios PROPERTIES TIMEOUT 1800
    ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR};BELAY_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()

# belay model: values parsed from --json (C++), then one test per kind of bad input.
find_package(nlohmann_json 3 REQUIRED)
belay_add_test(test_model_cli SOURCES test_model_cli.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET test_model_cli)
  target_compile_definitions(test_model_cli PRIVATE BELAY_EXE="$<TARGET_FILE:belay>"
                             BELAY_CLI_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(test_model_cli belay)
endif()
belay_cli_test(model-text 0 ARGS model rope_biped --frames rope_anchor
  MATCH "nq 17, nv 16" "rope_extension" "frame 'rope_anchor'" "Jacobian LOCAL_WORLD_ALIGNED")
belay_cli_test(model-unknown-name 2 ARGS model no_such_model
  MATCH "unknown model 'no_such_model'" "models found: .*rope_biped")
belay_cli_test(model-no-name 2 ARGS model MATCH "give a model NAME or --urdf")
belay_cli_test(model-missing-file 2 ARGS model --urdf no_such.urdf MATCH "no_such.urdf: cannot open")
belay_cli_test(model-urdf-syntax 2 ARGS model --urdf bad_urdf_syntax.urdf
  MATCH "bad_urdf_syntax.urdf: URDF does not parse")
belay_cli_test(model-planar 2 ARGS model --urdf bad_urdf_planar.urdf
  MATCH "bad_urdf_planar.urdf: joint 'slide2d': unsupported joint type 'planar'")
belay_cli_test(model-floating 2 ARGS model --urdf bad_urdf_floating.urdf
  MATCH "bad_urdf_floating.urdf: joint 'free_body': unsupported joint type 'floating' inside the tree")
belay_cli_test(model-two-roots 2 ARGS model --urdf bad_urdf_two_roots.urdf
  MATCH "bad_urdf_two_roots.urdf" "root" "orphan")
belay_cli_test(model-cycle 2 ARGS model --urdf bad_urdf_cycle.urdf MATCH "bad_urdf_cycle.urdf" "cycle")
belay_cli_test(model-two-parents 2 ARGS model --urdf bad_urdf_two_parents.urdf
  MATCH "bad_urdf_two_parents.urdf: link 'b'" "more than one joint")
belay_cli_test(model-unknown-frame 2 ARGS model rope_biped --frames left_foot,no_such_frame
  MATCH "--frames: unknown frame 'no_such_frame'" "known frames: .*rope_anchor")
belay_cli_test(model-q-size 2 ARGS model rope_biped --q 0,0,0
  MATCH "--q has 3 values, the model expects nq = 17")
belay_cli_test(model-v-size 2 ARGS model --urdf pendulum.urdf --fixed-base --v 1,2,3
  MATCH "--v has 3 values, the model expects nv = 2 \\(hinge, slider\\)")
belay_cli_test(model-a-size 2 ARGS model --urdf pendulum.urdf --fixed-base --a 1
  MATCH "--a has 1 values, the model expects nv = 2")
belay_cli_test(model-not-a-number 2 ARGS model --urdf pendulum.urdf --fixed-base --v 0.5,abc
  MATCH "--v: entry 1 \\('abc'\\) is not a number")
belay_cli_test(model-non-finite 2 ARGS model --urdf pendulum.urdf --fixed-base --q 0.5,inf
  MATCH "--q: entry 1 \\('inf'\\) is not a finite number")
belay_cli_test(model-overflow 2 ARGS model --urdf pendulum.urdf --fixed-base --a 1e999,0
  MATCH "--a: entry 0 \\('1e999'\\) is not a finite number")

# belay replay (core/run): re-evaluating a saved result; named terms; dt_per_action.
belay_add_test(test_replay SOURCES test_replay.cpp LIBS belay::run)
if(TARGET test_replay)
  add_dependencies(test_replay belay_plugin_classic_models belay_plugin_generic_terms
                   belay_plugin_multiple_shooting belay_plugin_integrators belay_plugin_ipopt)
  target_compile_definitions(test_replay PRIVATE BELAY_TEST_PLUGIN_DIR="${BELAY_PLUGIN_BUILD_DIR}"
                             BELAY_CLI_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()

# The rappelling scenarios of examples/rappelling: the paper's NLP sizes (Tables II, III;
# docs/rope_biped.md §9).
set(rappelling ${PROJECT_SOURCE_DIR}/examples/rappelling)
belay_cli_test(rappelling-jump-size 0 ARGS check ${rappelling}/jump.yaml
  MATCH "variables +5874" "constraints +6486 \\(5203 equalities, 1283 inequalities\\)")
belay_cli_test(rappelling-step-size 0 ARGS check ${rappelling}/step.yaml
  MATCH "variables +4399" "constraints +5044 \\(3936 equalities, 1108 inequalities\\)")
belay_cli_test(rappelling-gap-size 0 ARGS check ${rappelling}/gap.yaml
  MATCH "variables +4104" "constraints +4734")
belay_cli_test(rappelling-climb-size 0 ARGS check ${rappelling}/climb.yaml
  MATCH "variables +5579" "constraints +6384")
belay_cli_test(rappelling-jump-code-weights 0 ARGS check ${rappelling}/jump_code_weights.yaml
  MATCH "variables +5874" "constraints +6486")
belay_cli_test(rappelling-step-paper-weights 0 ARGS check ${rappelling}/step_paper_weights.yaml
  MATCH "variables +4399" "constraints +5044")
belay_cli_test(rappelling-gap-paper-weights 0 ARGS check ${rappelling}/gap_paper_weights.yaml
  MATCH "variables +4104" "constraints +4734")
foreach(scenario jump step gap climb)
  belay_cli_test(rappelling-${scenario}-improved 0 ARGS check ${rappelling}/${scenario}_improved.yaml
    MATCH "${scenario}_improved.yaml: ok")
endforeach()
belay_cli_test(rappelling-gap-relaxed 0 ARGS check ${rappelling}/gap_relaxed.yaml
  MATCH "gap_relaxed.yaml: ok" "constraints +4533" "contact_surface +8 rows")
belay_cli_test(rappelling-jump-improved-size 0 ARGS check ${rappelling}/jump_improved.yaml
  MATCH "variables +5874" "constraints +6367 \\(5084 equalities, 1283 inequalities\\)"
  "contact_surface +8 rows")
belay_cli_test(rappelling-dt-per-action 0 ARGS check ${rappelling}/jump.yaml
  --set horizon.dt_per_action=true MATCH "constraints +6576" "dt_per_action +90 rows")
belay_cli_test(replay-not-a-result 2 ARGS replay plot_no_format.json MATCH "not a belay result")
# belay replay --against: another config's rows at a saved result (here its own config again,
# then one with another horizon, which must be refused).
belay_cli_test(replay-against-solve 0 ARGS solve good.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/against
  MATCH "Solve_Succeeded")
belay_cli_test(replay-against-same 0 ARGS replay ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  --against good.yaml MATCH "against good.yaml" "every constraint holds")
belay_cli_test(replay-against-other-size 2 ARGS replay ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  --against good_30.yaml MATCH "good_30.yaml: its NLP has 154 variables, the result .*result.json has 104")
# belay solve --warm-start: from that solution the same problem takes a few iterations; with
# its multipliers too; a result of another size is refused.
belay_cli_test(warm-start 0 ARGS solve good.yaml --warm-start ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/warm MATCH "warm start from .*result.json" "Solve_Succeeded after [0-5] iterations")
belay_cli_test(warm-start-duals 0 ARGS solve good.yaml --warm-start ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  --warm-duals -o ${CMAKE_CURRENT_BINARY_DIR}/warm_duals MATCH "with its multipliers" "Solve_Succeeded after [0-5] iterations")
belay_cli_test(warm-start-other-size 2 ARGS solve good_30.yaml --warm-start ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/warm_bad MATCH "result.json: the result has 104 variables, the problem 154 variables")
belay_cli_test(warm-start-not-json 2 ARGS solve good.yaml --warm-start bad_syntax.yaml
  -o ${CMAKE_CURRENT_BINARY_DIR}/warm_bad MATCH "bad_syntax.yaml: .*parse")
belay_cli_test(warm-duals-alone 2 ARGS solve good.yaml --warm-duals
  -o ${CMAKE_CURRENT_BINARY_DIR}/warm_bad MATCH "--warm-duals needs --warm-start")
set_tests_properties(cli:replay-against-solve PROPERTIES FIXTURES_SETUP replay_against)
# belay solve --guess-from: a result on another grid (here 20 intervals for a problem of 30),
# resampled into the guess; not together with --warm-start.
belay_cli_test(guess-from 0 ARGS solve good_30.yaml --guess-from ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  -o ${CMAKE_CURRENT_BINARY_DIR}/guess_from MATCH "Solve_Succeeded")
belay_cli_test(guess-from-other-schedule 2 ARGS solve good_schedule.yaml
  --guess-from ${CMAKE_CURRENT_BINARY_DIR}/against/result.json -o ${CMAKE_CURRENT_BINARY_DIR}/guess_bad
  MATCH "result.json: the result's schedule has 0 spans, the problem's 2")
belay_cli_test(guess-from-and-warm-start 2 ARGS solve good_30.yaml
  --guess-from ${CMAKE_CURRENT_BINARY_DIR}/against/result.json
  --warm-start ${CMAKE_CURRENT_BINARY_DIR}/against/result.json -o ${CMAKE_CURRENT_BINARY_DIR}/guess_bad
  MATCH "--guess-from and --warm-start exclude each other")
set_tests_properties(cli:guess-from cli:guess-from-other-schedule cli:guess-from-and-warm-start
  PROPERTIES FIXTURES_REQUIRED replay_against)
# belay solve --continuation: the coarse grids first (20 -> 5 -> 10 intervals per span pair),
# each result written; factors out of order or with --warm-start refused.
belay_cli_test(continuation 0 ARGS solve good_schedule.yaml --continuation 0.25,0.5
  -o ${CMAKE_CURRENT_BINARY_DIR}/continuation
  MATCH "continuation 0 \\(6 intervals\\): Solve_Succeeded" "continuation 1 \\(10 intervals\\): Solve_Succeeded"
  "Solve_Succeeded after")
# --coarse-set: on the coarse grid only (an effort term 10 times the cost's raises the coarse
# objective from about 60 to the thousands; the fine problem keeps its own).
belay_cli_test(continuation-coarse-set 0 ARGS solve named_terms.yaml --continuation 0.5
  --coarse-set "terms.extra={plugin: regularization, options: {variables: [u], weight: 10.0, at: intervals}}"
  -o ${CMAKE_CURRENT_BINARY_DIR}/continuation_coarse_set
  MATCH "continuation 0 \\(10 intervals\\): Solve_Succeeded after [0-9]+ iterations, objective [1-9][0-9][0-9][0-9]\\."
  "Solve_Succeeded after [0-9]+ iterations, objective [0-9][0-9]\\.")
belay_cli_test(coarse-set-alone 2 ARGS solve named_terms.yaml --coarse-set terms.effort=null
  -o ${CMAKE_CURRENT_BINARY_DIR}/continuation_bad MATCH "--coarse-set needs --continuation")
belay_cli_test(continuation-order 2 ARGS solve good_schedule.yaml --continuation 0.5,0.25
  -o ${CMAKE_CURRENT_BINARY_DIR}/continuation_bad MATCH "the factors must increase")
belay_cli_test(continuation-factor 2 ARGS solve good_schedule.yaml --continuation 1.5
  -o ${CMAKE_CURRENT_BINARY_DIR}/continuation_bad MATCH "must be in \\(0, 1\\)")
set_tests_properties(cli:replay-against-same cli:replay-against-other-size cli:warm-start
  cli:warm-start-duals cli:warm-start-other-size PROPERTIES FIXTURES_REQUIRED replay_against)
belay_cli_test(replay-missing 2 ARGS replay no_such_result.json MATCH "no_such_result.json: cannot open")

# belay bench (apps/belay/bench): the runner and the --set text of sweep values directly (their
# sources compiled in), then the command end to end on benchmarks/sweeps/quick.yaml and on a run
# over its time limit; then bad sweep files, each exit code 2 naming the file, line and key.
find_package(fmt REQUIRED)
set(bench_src ${PROJECT_SOURCE_DIR}/apps/belay/bench)
belay_add_test(test_bench SOURCES test_bench.cpp ${bench_src}/sweep.cpp ${bench_src}/runner.cpp
               ${bench_src}/report.cpp LIBS belay::run fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET test_bench)
  target_include_directories(test_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps/belay)
  target_compile_definitions(test_bench PRIVATE BELAY_EXE="$<TARGET_FILE:belay>"
                             BELAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             BELAY_CLI_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             BELAY_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/bench")
  add_dependencies(test_bench belay belay_plugin_classic_models belay_plugin_generic_terms
                   belay_plugin_multiple_shooting belay_plugin_direct_collocation
                   belay_plugin_integrators belay_plugin_ipopt)
endif()
# belay bench on Slurm (bench/slurm): parsing Slurm's outputs, the manifest, the batch script
# run by bash, every way a task ends as a row; no cluster needed. Then slurm/slurm_test.py on a
# one-node cluster it starts (skipped without Slurm unless BELAY_REQUIRE_SLURM=1).
belay_add_test(test_bench_slurm SOURCES test_bench_slurm.cpp ${bench_src}/slurm.cpp
               ${bench_src}/sweep.cpp ${bench_src}/runner.cpp ${bench_src}/report.cpp
               LIBS belay::run fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET test_bench_slurm)
  target_include_directories(test_bench_slurm PRIVATE ${PROJECT_SOURCE_DIR}/apps/belay)
  target_compile_definitions(test_bench_slurm PRIVATE
                             BELAY_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/bench")
endif()
if(EXISTS /usr/bin/python3)
  add_test(NAME cli:bench-slurm
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.py --belay $<TARGET_FILE:belay>
            --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(cli:bench-slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
    ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR}")
endif()
belay_cli_test(bench-slurm-missing 2 ARGS bench ${PROJECT_SOURCE_DIR}/benchmarks/sweeps/quick.yaml --slurm
  MATCH "--slurm: sbatch is not on PATH")
set_property(TEST cli:bench-slurm-missing APPEND PROPERTY ENVIRONMENT "PATH=/nonexistent")
belay_cli_test(bench-collect-no-manifest 2 ARGS bench --collect ${CMAKE_CURRENT_SOURCE_DIR}/data
  MATCH "data/slurm/sweep.json: cannot open" "output directory of belay bench --slurm")
belay_cli_test(bench-wait-local 2 ARGS bench ${PROJECT_SOURCE_DIR}/benchmarks/sweeps/quick.yaml --wait
  MATCH "--wait, --partition, --mem and --array-max need --slurm")
belay_cli_test(bench-collect-and-sweep 2 ARGS bench ${PROJECT_SOURCE_DIR}/benchmarks/sweeps/quick.yaml
  --collect ${CMAKE_CURRENT_SOURCE_DIR}/data MATCH "a sweep file and --collect/--resubmit exclude each other")
belay_cli_test(bench-no-sweep 2 ARGS bench MATCH "give a sweep file \\(or --collect DIR, --resubmit DIR\\)")
set(sweeps ${PROJECT_SOURCE_DIR}/benchmarks/sweeps)
belay_cli_test(bench-dry-run 0 ARGS bench ${sweeps}/quick.yaml --dry-run
  MATCH "ok, 6 runs" "B1 N=10 hs/-/ipopt" "--set horizon.intervals=10"
        "--set 'transcription={plugin: direct_collocation, options: {method: hermite_simpson}}'")
belay_cli_test(bench-standard-valid 0 ARGS bench ${sweeps}/standard.yaml --dry-run
  MATCH "B1 N=200 radau3/-/ipopt" "B4 n=8 ms/rk4/ipopt" "jump ms/rk4/ipopt")
belay_cli_test(bench-missing-sweep 2 ARGS bench no_such_sweep.yaml MATCH "no_such_sweep.yaml")
# solve: {jit, threads}: belay solve's own flags on every run's command line; checked like any key.
belay_cli_test(bench-solve-flags 0 ARGS bench bench_solve_flags.yaml --dry-run
  MATCH "ok, 1 runs" " solve [^ ]*good.yaml --jit --threads 2 -o ")
belay_cli_test(bench-bad-solve-flags 2 ARGS bench bench_bad_solve_flags.yaml
  MATCH "bench_bad_solve_flags.yaml:4:" "solve.threads")
belay_cli_test(bench-bad-key 2 ARGS bench bench_bad_key.yaml
  MATCH "bench_bad_key.yaml:5:" "transcriptions\\[0\\].optoins" "unknown")
belay_cli_test(bench-unknown-plugin 2 ARGS bench bench_unknown_plugin.yaml
  MATCH "bench_unknown_plugin.yaml:5:" "solvers\\[0\\].plugin" "ipot" "ipopt")
belay_cli_test(bench-missing-problem 2 ARGS bench bench_missing_file.yaml
  MATCH "bench_missing_file.yaml:4:" "problems\\[1\\].config" "no such file: .*no_such_problem.yaml")
belay_cli_test(bench-bad-pattern 2 ARGS bench bench_bad_pattern.yaml
  MATCH "bench_bad_pattern.yaml:7:" "exclude\\[0\\].transcription" "no transcription is called 'hermite'")
belay_cli_test(bench-bad-set 2 ARGS bench bench_bad_set.yaml
  MATCH "bench_bad_set.yaml:6:" "horizon.intervalz" "in run B1")
belay_cli_test(bench-bad-option 2 ARGS bench bench_bad_option.yaml
  MATCH "bench_bad_option.yaml:7:" "transcription.options.degree" "in run B1 radau9/-/ipopt|in run B1 radau9/rk4/ipopt")
belay_cli_test(bench-no-runs 2 ARGS bench bench_empty.yaml MATCH "bench_empty.yaml" "leave no run")
belay_cli_test(bench-optional 0 ARGS bench bench_optional.yaml --dry-run
  MATCH "note: solvers\\[1\\]: the nlp_solver plugin 'no_such_solver' is not installed"
        "ok, 2 runs")

# Robustness (issue 16): interrupted and time-limited solves keep their last iterate, hostile
# inputs are refused with exit 2, solves are reproducible; SolveStop and the limits of core/run.
if(EXISTS /usr/bin/python3)
  foreach(case interrupt sigterm time-limit reproducible hostile)
    add_test(NAME cli:robust-${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/robust_test.py --belay $<TARGET_FILE:belay>
              --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/robust/${case} ${case})
    set_tests_properties(cli:robust-${case} PROPERTIES TIMEOUT 400
      ENVIRONMENT "BELAY_PLUGIN_PATH=${BELAY_PLUGIN_BUILD_DIR}")
  endforeach()
endif()
belay_cli_test(robust-huge-horizon 2 ARGS check ${PROJECT_SOURCE_DIR}/benchmarks/problems/cart_pole.yaml
  --set horizon.intervals=1000000000
  MATCH "--set horizon.intervals=1000000000" "horizon.intervals" "about 5e\\+09 variables"
        "more than this machine's memory")
belay_add_test(test_run_robust SOURCES test_stop.cpp test_run_limits.cpp LIBS belay::run)
# The riccati solver refuses what its recursion cannot take, before solving: implicit dynamics
# (collocation); and it solves B3 from the command line in Ipopt's 11 iterations.
belay_cli_test(riccati-refuses-collocation 2
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/cart_pole_hs.yaml --set solver.plugin=riccati
       -o ${CMAKE_CURRENT_BINARY_DIR}/riccati-hs
  MATCH "invalid input" "needs explicit dynamics" "collocation")
belay_cli_test(riccati-solves-b3 0
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/brachistochrone.yaml --set solver.plugin=riccati
       -o ${CMAKE_CURRENT_BINARY_DIR}/riccati-b3
  MATCH "EXIT: Solve_Succeeded" "Solve_Succeeded after 11 iterations, objective 1.8017475")

# --threads: the evaluations on two threads, the same iterations and objective as on one.
belay_cli_test(solve-threads 0
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/brachistochrone.yaml --set solver.plugin=riccati
       --threads 2 -o ${CMAKE_CURRENT_BINARY_DIR}/solve-threads
  MATCH "evaluations on 2 threads" "Solve_Succeeded after 11 iterations, objective 1.8017475")
# --jit: the NLP's block functions as native code (cached in the build tree), bitwise the
# interpreter's values, so the same iterations and objective; a compiler that fails is named.
belay_cli_test(solve-jit 0
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/brachistochrone.yaml --set solver.plugin=riccati
       --jit --threads 2 -o ${CMAKE_CURRENT_BINARY_DIR}/solve-jit
  MATCH "native code for [0-9]+ block functions" "Solve_Succeeded after 11 iterations, objective 1.8017475")
belay_cli_test(solve-jit-compiler 2
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/brachistochrone.yaml --jit
       --jit-compiler /nonexistent/belay-no-such-cc -o ${CMAKE_CURRENT_BINARY_DIR}/solve-jit-compiler
  MATCH "native code for block '" "belay-no-such-cc")
# With --continuation the coarse levels are compiled too: one line before the coarse result,
# one after it for the problem itself.
belay_cli_test(solve-jit-continuation 0
  ARGS solve good_schedule.yaml --continuation 0.5 --jit -o ${CMAKE_CURRENT_BINARY_DIR}/solve-jit-continuation
  MATCH "native code for [0-9]+ block functions(.|\n)*continuation 0 \\(10 intervals\\): Solve_Succeeded(.|\n)*native code for [0-9]+ block functions(.|\n)*Solve_Succeeded after")
set_property(TEST cli:solve-jit cli:solve-jit-compiler cli:solve-jit-continuation APPEND PROPERTY ENVIRONMENT
  "BELAY_JIT_CACHE=${CMAKE_CURRENT_BINARY_DIR}/jit-cache")
belay_cli_test(solve-threads-range 2
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/brachistochrone.yaml --threads 0
       -o ${CMAKE_CURRENT_BINARY_DIR}/solve-threads-range
  MATCH "--threads")

# The riccati solver at a tolerance it cannot reach (the chain, tol 1e-15): its line search
# fails at round-off level. When is chance: with acceptable_iter 15 the solve may end at the
# acceptable level before it happens (a change of rounding, libxsmm's kernels, made it so), so
# acceptable_iter is out of reach and the round-off iterations go on until a line search fails.
# With Ipopt's soft restoration phase on, a soft step ('s') is tried there; whether it lowers the
# primal-dual error by Ipopt's factor 0.9999 is chance too, so the first run takes a factor of
# 10, which accepts any step that does not multiply the error by ten: the soft step is then
# taken, whatever the rounding. Without it, the line search's failure at an acceptable point
# ends the solve there instead of starting a restoration phase. The chain's end-point rows stay
# a border (terminal_rows auto would push them back).
belay_cli_test(riccati-soft-restoration 0
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/hanging_chain_n4.yaml --set solver.plugin=riccati
       --set solver.options.terminal_rows=border
       --set solver.options.tol=1e-15 --set solver.options.soft_resto_pderror_reduction_factor=10
       --set solver.options.acceptable_iter=1000 --set solver.options.max_iter=300
       -o ${CMAKE_CURRENT_BINARY_DIR}/riccati-soft-restoration
  MATCH "[0-9]s  1" "Solved_To_Acceptable_Level after [0-9]+ iterations")
belay_cli_test(riccati-no-soft-restoration 0
  ARGS solve ${PROJECT_SOURCE_DIR}/benchmarks/problems/hanging_chain_n4.yaml --set solver.plugin=riccati
       --set solver.options.terminal_rows=border
       --set solver.options.tol=1e-15 --set solver.options.acceptable_iter=1000
       --set solver.options.max_iter=300 -o ${CMAKE_CURRENT_BINARY_DIR}/riccati-no-soft-restoration
  MATCH "Restoration phase called at an acceptable point" "Solved_To_Acceptable_Level after [0-9]+ iterations")

# guess.fit_controls (examples/rappelling/options/fit_controls.yaml): the short jump's guessed
# controls fitted to its states before the solve (run/guess_fit.hpp), reported on one line; the
# guess's free fall misses the base's vertical under-actuation row by 62 kg x 0.01 m/s^2.
belay_cli_test(solve-fit-controls 0
  ARGS solve mini_jump_fit.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/solve-fit-controls
  MATCH "guess controls fitted on 11 stages \\([0-9]+ iterations\\): largest row miss 0.62 -> "
        "Solve_Succeeded")
