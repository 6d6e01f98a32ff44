# Script mode: the end-to-end check of the firmware image under QEMU.
#   cmake -D GEN=replay_gen -D IMAGE=untangle_replay.elf -D QEMU=qemu-system-arm
#         -D WORK=dir -D CASE=match|mismatch|assert|missing -P qemu_replay_test.cmake
# match     the host's recording replays bit-identically: exit 0, mismatches=0
# mismatch  one recorded output bit flipped: exit 1, exactly that tick and field reported
# assert    a failed assert ends the run with 134 and its message (never a hang)
# missing   no replay file: a non-zero exit, not a pass
# board     the board image (IMAGE=untangle_board.elf) runs its loop and exits 0
# simulated GEN=sim_host, SCENARIO=file: `sim_host run --record` writes the replay of
#           a simulated trial with an obstacle; the image reproduces it bit for bit
# The fixed-point image (IMAGE=untangle_replay_q20.elf, MACHINE=mps2-an385) is
# compared by the decision rule, not bit for bit:
# fixed_match      the scripted recording: exit 0, violations=0, r within epsilon
# fixed_simulated  as `simulated`, by the decision rule
# fixed_detects    the recording's stuck flag flipped at one tick away from any
#                  threshold: exit 1, a violation reported
# MACHINE (default mps2-an386) is the QEMU board.
# Missing QEMU or a missing image is a failure, never a skip.
cmake_minimum_required(VERSION 3.25)
foreach(v GEN IMAGE QEMU WORK CASE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "qemu_replay_test: ${v} not given")
  endif()
endforeach()
find_program(qemu_path NAMES ${QEMU})
if(NOT qemu_path)
  message(FATAL_ERROR "FAIL: ${QEMU} not found (make deps installs qemu-system-arm)")
endif()
find_program(timeout_path timeout)
if(NOT timeout_path)
  message(FATAL_ERROR "FAIL: coreutils timeout not found: a QEMU run must never hang")
endif()
if(NOT EXISTS "${IMAGE}")
  message(FATAL_ERROR "FAIL: firmware image ${IMAGE} missing (run `make firmware`)")
endif()
file(MAKE_DIRECTORY "${WORK}")

if(NOT DEFINED MACHINE)
  set(MACHINE mps2-an386)
endif()
set(replay "${WORK}/${CASE}.replay")
set(gen_args "")
set(corrupt_tick 777)
set(flip_tick 300)  # FL in stance, far from any threshold
if(CASE STREQUAL "mismatch")
  set(gen_args --corrupt-output ${corrupt_tick})
elseif(CASE STREQUAL "fixed_detects")
  set(gen_args --flip-stuck ${flip_tick})
endif()
if(CASE MATCHES "^(match|mismatch|fixed_match|fixed_detects)$")
  execute_process(COMMAND ${GEN} ${replay} ${gen_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "FAIL: replay generator failed (${rc})")
  endif()
elseif(CASE STREQUAL "missing")
  file(REMOVE "${replay}")
elseif(CASE STREQUAL "simulated" OR CASE STREQUAL "fixed_simulated")
  if(NOT DEFINED SCENARIO)
    message(FATAL_ERROR "qemu_replay_test: SCENARIO not given")
  endif()
  file(REMOVE_RECURSE "${WORK}/${CASE}")
  execute_process(COMMAND ${GEN} run ${SCENARIO} --record --log none --out ${WORK}/${CASE}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "FAIL: sim_host run --record failed (${rc})")
  endif()
  set(replay "${WORK}/${CASE}/trial_0.replay")
endif()

set(semihosting "enable=on,target=native,arg=untangle_replay,arg=${replay}")
if(CASE STREQUAL "board")
  set(semihosting "enable=on,target=native")
endif()
if(CASE STREQUAL "assert")
  string(APPEND semihosting ",arg=--assert-self-test")
endif()
# The check runs the loop at the recorded 1 kHz: 1600 ticks take ~1.6 s; 60 s is a hang.
set(cmd ${timeout_path} --kill-after=5 60 ${qemu_path} -M ${MACHINE} -nographic -monitor none -serial none
        -semihosting-config ${semihosting} -kernel ${IMAGE})
string(REPLACE ";" " " cmd_text "${cmd}")
message(STATUS "${cmd_text}")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY ${WORK})
# QEMU sends semihosting console output to stderr or stdout depending on its
# chardev set-up: check both.
set(out "${out}${err}")
message(STATUS "exit ${rc}\n${out}")
if(rc EQUAL 124 OR rc EQUAL 137)
  message(FATAL_ERROR "FAIL: QEMU timed out (the image hung)")
endif()

# Fails the test with `why` unless QEMU exited with `expected`.
function(require_exit expected why)
  if(NOT rc EQUAL expected)
    message(FATAL_ERROR "${why}")
  endif()
endfunction()

if(CASE STREQUAL "simulated" OR CASE STREQUAL "match")
  # Every tick replayed, every output bit equal to the host's.
  require_exit(0 "FAIL: image exit code ${rc}, expected 0: the target differs from the host's board")
  if(NOT out MATCHES "replay-check: ticks=([0-9]+)/([0-9]+) mismatches=0 first_mismatch=none")
    message(FATAL_ERROR "FAIL: no all-matched summary line")
  endif()
  if(NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2 OR CMAKE_MATCH_1 LESS 1000)
    message(FATAL_ERROR "FAIL: replayed ${CMAKE_MATCH_1} of ${CMAKE_MATCH_2} ticks")
  endif()
  # The generated recording carries a corrupted planner frame on purpose.
  if(CASE STREQUAL "match" AND NOT out MATCHES "link_rejected=[1-9]")
    message(FATAL_ERROR "FAIL: the corrupted planner frame was not rejected on the target")
  endif()
elseif(CASE STREQUAL "fixed_match" OR CASE STREQUAL "fixed_simulated")
  # Every tick replayed in Q20; r within epsilon and decisions by the rule.
  require_exit(0 "FAIL: Q20 image exit code ${rc}, expected 0: the fixed-point board breaks the decision rule")
  if(NOT out MATCHES "replay-check-q20: ticks=([0-9]+)/([0-9]+) max_dr_uNm=([0-9]+) .* transitions=([0-9]+) .* violations=0 ")
    message(FATAL_ERROR "FAIL: no passing Q20 summary line")
  endif()
  if(NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2 OR CMAKE_MATCH_1 LESS 1000)
    message(FATAL_ERROR "FAIL: replayed ${CMAKE_MATCH_1} of ${CMAKE_MATCH_2} ticks")
  endif()
  if(CMAKE_MATCH_3 GREATER 50000 OR CMAKE_MATCH_4 LESS 2)
    message(FATAL_ERROR "FAIL: max |dr| ${CMAKE_MATCH_3} uN m, ${CMAKE_MATCH_4} transitions")
  endif()
elseif(CASE STREQUAL "fixed_detects")
  require_exit(1 "FAIL: Q20 image exit code ${rc}, expected 1: a flipped decision went unnoticed")
  if(NOT out MATCHES "violations=[1-9][0-9]* first=tick:${flip_tick},")
    message(FATAL_ERROR "FAIL: the flipped decision at tick ${flip_tick} was not the first violation")
  endif()
elseif(CASE STREQUAL "mismatch")
  require_exit(1 "FAIL: image exit code ${rc}, expected 1 for a mismatch")
  if(NOT out MATCHES "mismatches=1 first_mismatch=tick:${corrupt_tick},residual_Nm\\[0\\]\\[1\\]")
    message(FATAL_ERROR "FAIL: the flipped bit was not reported as the one mismatch")
  endif()
elseif(CASE STREQUAL "assert")
  require_exit(134 "FAIL: exit code ${rc}, expected 134 from the failed assert")
  if(NOT out MATCHES "assertion failed: self-test")
    message(FATAL_ERROR "FAIL: no assert message")
  endif()
elseif(CASE STREQUAL "board")
  require_exit(0 "FAIL: board image exit code ${rc}, expected 0")
  # No planner on the emulated board: the link must be timed out (safe mode).
  if(NOT out MATCHES "board: ticks=500 overruns=[0-9]+ worst_tick_cycles=[0-9]+ link_timed_out=1 status_frames=50")
    message(FATAL_ERROR "FAIL: no board summary line")
  endif()
elseif(CASE STREQUAL "missing")
  if(rc EQUAL 0)
    message(FATAL_ERROR "FAIL: the image passed without a replay file")
  endif()
endif()
message(STATUS "PASS: ${CASE}")
