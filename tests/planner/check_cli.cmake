# Runs the planner's command-line tools and checks their exact output format and exit codes.
# Arguments: BENCH, COMPLETENESS, CASES_TOOL, PLANNER (executables), DATA (test data dir), WORK (scratch dir).
file(MAKE_DIRECTORY ${WORK})

function(run_expect rc_expected)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT "${rc}" STREQUAL "${rc_expected}")
    message(FATAL_ERROR "`${ARGN}` exited ${rc}, expected ${rc_expected}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex what)
  if(NOT "${text}" MATCHES "${regex}")
    message(FATAL_ERROR "${what}: `${text}` does not match `${regex}`")
  endif()
endfunction()

# --- planner_bench: one `psi theta phi` (or `none`) line per case, then `median_us=X p99_us=Y`.
set(num "-?[0-9]+\\.[0-9]+")
foreach(variant fast paper)
  run_expect(0 ${BENCH} --cases ${DATA}/cases_small.txt --variant ${variant})
  string(REGEX REPLACE "\n$" "" body "${OUT}")
  string(REPLACE "\n" ";" lines "${body}")
  list(LENGTH lines n)
  if(NOT n EQUAL 6)
    message(FATAL_ERROR "planner_bench --variant ${variant}: expected 5 case lines + 1 summary, got ${n}:\n${OUT}")
  endif()
  list(GET lines 5 last)
  expect_match("${last}" "^median_us=[0-9]+\\.[0-9]+ p99_us=[0-9]+\\.[0-9]+$" "summary line")
  foreach(i RANGE 0 4)
    list(GET lines ${i} line)
    expect_match("${line}" "^(${num} ${num} ${num}|none)$" "case line ${i}")
  endforeach()
  list(GET lines 0 identity)
  expect_match("${identity}" "^-?0\\.000000000000 -?0\\.000000000000 -?0\\.000000000000$" "identity case")
endforeach()
# The fast variant's pure yaw case (0.5 rad about z) is one z action.
run_expect(0 ${BENCH} --cases ${DATA}/cases_small.txt --variant fast --step-deg 2)
string(REPLACE "\n" ";" lines "${OUT}")
list(GET lines 1 yaw)
expect_match("${yaw}" "^0\\.500000000000 0\\.000000000000 0\\.000000000000$" "pure yaw case")

# Bad files and flags: a clear message, exit 2.
run_expect(2 ${BENCH} --cases ${WORK}/does_not_exist.txt)
expect_match("${ERR}" "cannot open" "missing file message")
run_expect(2 ${BENCH} --cases ${DATA}/cases_bad_line.txt)
expect_match("${ERR}" "line 2" "bad line message")
run_expect(2 ${BENCH} --cases ${DATA}/cases_non_unit.txt)
expect_match("${ERR}" "not unit" "non-unit message")
run_expect(2 ${BENCH} --cases ${DATA}/cases_small.txt --variant slow)
run_expect(2 ${BENCH} --cases ${DATA}/cases_small.txt --rho 0)
expect_match("${ERR}" "--rho" "rho message")
run_expect(2 ${BENCH} --cases ${DATA}/cases_small.txt --rho nan)
run_expect(2 ${BENCH} --cases ${DATA}/cases_small.txt --step-deg -1)
expect_match("${ERR}" "--step-deg" "step message")
run_expect(2 ${BENCH} --cases ${DATA}/cases_small.txt --step-deg abc)
run_expect(2 ${BENCH})
file(WRITE ${WORK}/empty.txt "# nothing\n")
run_expect(2 ${BENCH} --cases ${WORK}/empty.txt)

# --- planner_cases writes a file planner_bench reads back.
run_expect(0 ${CASES_TOOL} --n 20 --seed 3)
file(WRITE ${WORK}/random20.txt "${OUT}")
run_expect(0 ${BENCH} --cases ${WORK}/random20.txt --variant fast)
string(REGEX MATCHALL "\n" nl "${OUT}")
list(LENGTH nl n)
if(NOT n EQUAL 21)
  message(FATAL_ERROR "planner_bench on 20 cases printed ${n} lines")
endif()

# --- planner_completeness: the summary line, exit 0 when complete, exit 2 on a bad flag.
run_expect(0 ${COMPLETENESS} --n 2000 --variant fast)
expect_match("${OUT}" "completeness variant=fast cases=[0-9]+ failures=0 " "completeness line")
run_expect(2 ${COMPLETENESS} --n 10 --rho -1)

# --- planner process: bad flags and configuration exit 2 without touching the bus.
run_expect(2 ${PLANNER} --translation_axes xyz)
expect_match("${ERR}" "translation_axes" "axes message")
run_expect(2 ${PLANNER} --palm_stroke_deg -5)
run_expect(2 ${PLANNER} --config ${WORK}/does_not_exist.json)
run_expect(2 ${PLANNER} --no-such-flag)

# --- a bus that cannot be opened is a missing dependency: exit 3 with the reason.
run_expect(3 ${PLANNER} --lcm-url "nosuchprovider://")
expect_match("${ERR}" "cannot open LCM" "bus failure message")
